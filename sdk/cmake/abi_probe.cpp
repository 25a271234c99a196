// Compiled and run by protoplan_add_plugin() at configure time with the plugin project's
// compiler and flags; prints the ABI tag that goes into the generated plugin metadata.
#include "protoplan/abi.h"

#include <cstdio>

int main() {
    std::puts(PROTOPLAN_ABI_TAG);
    return 0;
}
