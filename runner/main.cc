#include "runner/cli.h"

int main(int argc, char** argv) { return demcal::runner::run_cli(argc, argv); }
