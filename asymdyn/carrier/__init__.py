"""Job B (seed 001): a carrier driven by unbalanced flywheels, optionally in an ideal fluid."""
