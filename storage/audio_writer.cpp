#include "storage/audio_writer.h"

#include <sndfile.h>

#include "core/error.h"
#include "storage/file_util.h"

namespace choreo::storage {

void WriteWav(const std::string& path, const float* samples, std::size_t frames, int channels,
              int sample_rate, const AudioWriteOptions& options) {
  Require(channels >= 1 && channels <= 8, ErrorKind::kInvalidInput,
          path + ": cannot write " + std::to_string(channels) + " audio channels");
  Require(sample_rate >= 1000 && sample_rate <= 384000, ErrorKind::kInvalidInput,
          path + ": sample rate " + std::to_string(sample_rate) + " Hz is not supported");
  Require(options.bits == 16 || options.bits == 24, ErrorKind::kInvalidInput,
          path + ": only 16 and 24-bit WAV files are written");
  EnsureParentFolder(path);
  TemporaryFile temporary(path);
  SF_INFO info{};
  info.samplerate = sample_rate;
  info.channels = channels;
  info.format = SF_FORMAT_WAV | (options.bits == 16 ? SF_FORMAT_PCM_16 : SF_FORMAT_PCM_24);
  SNDFILE* file = sf_open_fd(temporary.fd(), SFM_WRITE, &info, SF_FALSE);
  Require(file != nullptr, ErrorKind::kIo,
          path + ": cannot write: " + std::string(sf_strerror(nullptr)));
  // Clip rather than wrap samples outside [-1, 1].
  sf_command(file, SFC_SET_CLIPPING, nullptr, SF_TRUE);
  const sf_count_t written = sf_writef_float(file, samples, static_cast<sf_count_t>(frames));
  const std::string write_error = sf_strerror(file);
  const int closed = sf_close(file);
  Require(written == static_cast<sf_count_t>(frames) && closed == 0, ErrorKind::kIo,
          path + ": cannot write (disk full?): " + write_error);
  temporary.Commit();
}

}  // namespace choreo::storage
