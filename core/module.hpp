#pragma once
// cfplan's own shared modules: the folders that wrap a heavy library (solvers/ Ipopt,
// geometry/ FCL) build their backend as libcfplan_<name>.so, loaded on first use. A
// command that never solves an NLP nor measures a mesh then never loads those libraries
// and their dependencies: loading them cost `cfplan check` 12 of its 18 ms of start-up.
#include <string>

namespace cfplan {

/// The address of `symbol` (an extern "C" entry point) in libcfplan_<module>.so, loading
/// the module the first time. Looked for in $CFPLAN_MODULE_DIR when it is set (only
/// there), else beside the binary or library holding this code (and in its ../lib/cfplan),
/// then in the build tree. Throws
/// Error (invalid input: the installation is incomplete) naming every place tried.
void* moduleSymbol(const std::string& module, const char* symbol);

}  // namespace cfplan
