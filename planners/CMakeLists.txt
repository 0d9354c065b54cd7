# Planners (guidance, look-ahead, offline optimisation) arrive with issues 4 and 5.
