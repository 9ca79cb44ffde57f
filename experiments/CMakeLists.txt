# Command-line programs: run an episode or a plan file, generate data, train, plan, the tables.
