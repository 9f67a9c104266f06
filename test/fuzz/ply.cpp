// libFuzzer harness of the ply reader of the cloud file loader (cloud_file_harness.h).
#include "cloud_file_harness.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return me_fuzz::fuzzCloudFile(".ply", data, size);
}
