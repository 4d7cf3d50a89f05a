#include "storage/aist_layout.h"

#include <cctype>
#include <filesystem>
#include <sstream>
#include <system_error>

#include "storage/file_util.h"

namespace choreo::storage::aist {
namespace {

bool IsUpper(char c) {
  return std::isupper(static_cast<unsigned char>(c)) != 0;
}
bool IsDigit(char c) {
  return std::isdigit(static_cast<unsigned char>(c)) != 0;
}
bool IsBlank(char c) {
  return std::isspace(static_cast<unsigned char>(c)) != 0;
}

}  // namespace

bool IsMusicId(const std::string& id) {
  return id.size() == 4 && id[0] == 'm' && IsUpper(id[1]) && IsUpper(id[2]) && IsDigit(id[3]);
}

std::string MusicId(const std::string& sequence_name) {
  std::istringstream in(sequence_name);
  std::string field;
  for (int i = 0; i < 5; ++i) {
    if (!std::getline(in, field, '_')) return "";
  }
  return IsMusicId(field) ? field : "";
}

std::string MusicGenre(const std::string& music_id) {
  return music_id.substr(1, 2);
}

std::optional<SequenceStyle> SequenceStyleOf(const std::string& sequence_name) {
  const auto is_code = [](const std::string& field, char first) {
    return field.size() == 3 && field[0] == first && IsUpper(field[1]) && IsUpper(field[2]);
  };
  std::istringstream in(sequence_name);
  SequenceStyle style;
  if (!std::getline(in, style.genre, '_') || !std::getline(in, style.situation, '_'))
    return std::nullopt;
  if (!is_code(style.genre, 'g') || !is_code(style.situation, 's')) return std::nullopt;
  return style;
}

std::optional<double> StartBpm(const std::string& music_id) {
  if (!IsMusicId(music_id)) return std::nullopt;
  const int digit = music_id[3] - '0';
  if (MusicGenre(music_id) == "HO") return digit * 5 + 110.0;
  return digit * 10 + 80.0;
}

std::string SplitFile(const std::string& corpus, const std::string& split) {
  return (std::filesystem::path(corpus) / "splits" / ("crossmodal_" + split + ".txt")).string();
}

std::set<std::string> ReadNameList(const std::string& path) {
  std::set<std::string> names;
  std::istringstream in(ReadFile(path));
  for (std::string line; std::getline(in, line);) {
    std::size_t b = 0, e = line.size();
    while (b < e && IsBlank(line[b])) ++b;
    while (e > b && IsBlank(line[e - 1])) --e;
    if (b < e && line[b] != '#') names.insert(line.substr(b, e - b));
  }
  return names;
}

std::set<std::string> ReadIgnoreList(const std::string& corpus) {
  const std::filesystem::path file = std::filesystem::path(corpus) / kIgnoreListFile;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) return {};
  return ReadNameList(file.string());
}

}  // namespace choreo::storage::aist
