// The command line: flags -> RenderRequest, errors -> exit codes (2 bad input, 1 internal).
#pragma once

namespace panomap {
int run_cli(int argc, char** argv);
}
