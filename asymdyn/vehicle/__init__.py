"""Job A (seed 000): vertical dynamics of asymmetric rail and road vehicles."""
