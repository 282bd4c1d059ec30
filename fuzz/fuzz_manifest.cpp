// libFuzzer: the blob manifest reader on arbitrary bytes. The blobs it names are read from
// fuzz/manifest_blobs/ (the inventory's six poly4d blobs), so that mutations of a real
// manifest reach the checks of regions, offsets, ids and start times, not only the parser.
// A cfplan::Error is the expected answer to bad input; anything else is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.hpp"
#include "export/manifest.hpp"

#ifndef CFPLAN_FUZZ_BLOBS
#error "CFPLAN_FUZZ_BLOBS must name the folder of the blobs"
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string content(reinterpret_cast<const char*>(data), size);
  try {
    const cfplan::firmware::ManifestFlight f = cfplan::firmware::readManifest(CFPLAN_FUZZ_BLOBS "/fuzz.poly4d.manifest.json", content);
    (void)f.flight.duration_s();
  } catch (const cfplan::Error&) {
    // invalid input, reported as such
  }
  return 0;
}
