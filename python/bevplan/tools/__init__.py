"""What a person runs and reads: the command line, the Table 2 report and experiment, figures
and trajectory files. Loaded only when used: it brings matplotlib and tqdm."""
