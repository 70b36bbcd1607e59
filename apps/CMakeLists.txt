# the executables (issue 4)
