"""One module per notebook: run an experiment for a budget and a seed, return a frozen result, plot it."""
