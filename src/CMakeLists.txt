# Compiled layers on top of the header-only core (I/O, Ceres) are added here.
