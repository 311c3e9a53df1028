# models of dynamics
