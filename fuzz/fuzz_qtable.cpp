// libFuzzer entry: tacksim::fuzz::QTable (fuzz/harnesses.h). scripts/fuzz.sh builds and runs it.
#include "fuzz/harnesses.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  tacksim::fuzz::Guard(tacksim::fuzz::QTable, data, size);
  return 0;
}
