"""Views: plots and reports drawn from result objects."""
