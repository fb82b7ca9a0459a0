add_subdirectory(peral)
