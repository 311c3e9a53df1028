# models of statemachine
