#include "app/cli.h"

int main(int argc, char** argv) {
  return panomap::run_cli(argc, argv);
}
