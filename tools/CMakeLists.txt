add_subdirectory(liespline)
