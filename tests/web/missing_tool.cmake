# The command of a viewer test whose tool is missing (tests/CMakeLists.txt): fail, saying what to install.
message(FATAL_ERROR "${MESSAGE}")
