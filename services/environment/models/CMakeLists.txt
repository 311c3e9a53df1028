# models of environment
