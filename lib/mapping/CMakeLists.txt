beyond_module(mapping DEPS beyond::render beyond::task)
