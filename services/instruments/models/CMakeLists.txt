# models of instruments
