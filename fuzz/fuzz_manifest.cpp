// libFuzzer entry: tacksim::fuzz::Manifest (fuzz/harnesses.h). scripts/fuzz.sh builds and runs it.
#include "fuzz/harnesses.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  tacksim::fuzz::Guard(tacksim::fuzz::Manifest, data, size);
  return 0;
}
