// libFuzzer target: decoding a WAV file (storage/audio_file.cpp through libsndfile).
#include "fuzz/fuzz_support.h"
#include "storage/audio_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = choreo::fuzz::WriteInput("song.wav", choreo::fuzz::Bytes(data, size));
  choreo::fuzz::Refusing([&] { choreo::storage::LoadAudio(path, 0); });
  return 0;
}
