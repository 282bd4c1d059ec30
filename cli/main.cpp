#include <iostream>

#include "cli/app.hpp"

int main(int argc, char** argv) { return cfplan::cli::runMain(argc, argv, std::cout, std::cerr); }
