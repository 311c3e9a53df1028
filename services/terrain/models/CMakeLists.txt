# models of terrain
