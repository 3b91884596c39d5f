// libFuzzer entry: tacksim::fuzz::LiveMessage (fuzz/harnesses.h). scripts/fuzz.sh builds and runs
// it.
#include "fuzz/harnesses.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  tacksim::fuzz::Guard(tacksim::fuzz::LiveMessage, data, size);
  return 0;
}
