beyond_module(agents DEPS beyond::task beyond::render beyond::mapping)
