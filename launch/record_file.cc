#include "launch/record_file.h"

#include <filesystem>
#include <stdexcept>

#include <zlib.h>

namespace hpp {
namespace {

// Text is handed to zlib / stdio in pieces of this size.
constexpr std::size_t kChunk = 1u << 20;

gzFile Gz(void* p) { return static_cast<gzFile>(p); }

std::string GzError(void* gz) {
  int code = Z_OK;
  const char* text = gzerror(Gz(gz), &code);
  return code == Z_ERRNO ? std::string("I/O error") : std::string(text != nullptr ? text : "zlib error");
}

}  // namespace

std::string RecordFileName(const std::string& topic, bool compressed) {
  return topic + (compressed ? ".csv.gz" : ".csv");
}

std::string FindRecordFile(const std::string& record_dir, const std::string& topic) {
  const std::filesystem::path dir(record_dir);
  const std::filesystem::path gz = dir / RecordFileName(topic, true);
  std::error_code ec;
  if (std::filesystem::exists(gz, ec)) return gz.string();
  return (dir / RecordFileName(topic, false)).string();
}

RecordFileWriter::RecordFileWriter(const std::string& path, bool compress, int level) : path_(path) {
  if (compress) {
    if (level < 1 || level > 9) throw std::invalid_argument("record: gzip level must be 1..9, got " + std::to_string(level));
    const std::string mode = "wb" + std::to_string(level);
    gz_ = gzopen(path.c_str(), mode.c_str());
    if (gz_ == nullptr) throw std::runtime_error("recorder: cannot write " + path);
    gzbuffer(Gz(gz_), 256 * 1024);
  } else {
    plain_ = std::fopen(path.c_str(), "wb");
    if (plain_ == nullptr) throw std::runtime_error("recorder: cannot write " + path);
  }
  buffer_.reserve(kChunk + 4096);
}

RecordFileWriter::~RecordFileWriter() {
  if (gz_ != nullptr) gzclose(Gz(gz_));
  if (plain_ != nullptr) std::fclose(plain_);
}

void RecordFileWriter::Append(std::string_view text) {
  buffer_.append(text);
  if (buffer_.size() >= kChunk) Flush();
}

void RecordFileWriter::Flush() {
  if (buffer_.empty()) return;
  if (gz_ != nullptr) {
    const int n = gzwrite(Gz(gz_), buffer_.data(), static_cast<unsigned>(buffer_.size()));
    if (n <= 0 || static_cast<std::size_t>(n) != buffer_.size()) {
      throw std::runtime_error("recorder: write failed for " + path_ + ": " + GzError(gz_));
    }
  } else if (std::fwrite(buffer_.data(), 1, buffer_.size(), plain_) != buffer_.size()) {
    throw std::runtime_error("recorder: write failed for " + path_);
  }
  buffer_.clear();
}

void RecordFileWriter::Close() {
  Flush();
  if (gz_ != nullptr) {
    const int rc = gzclose(Gz(gz_));
    gz_ = nullptr;
    if (rc != Z_OK) throw std::runtime_error("recorder: write failed for " + path_ + " (gzclose " + std::to_string(rc) + ")");
  }
  if (plain_ != nullptr) {
    const int rc = std::fclose(plain_);
    plain_ = nullptr;
    if (rc != 0) throw std::runtime_error("recorder: write failed for " + path_);
  }
}

RecordLineReader::RecordLineReader(const std::string& path) : path_(path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw std::runtime_error("cannot read " + path);
  gz_ = gzopen(path.c_str(), "rb");
  if (gz_ == nullptr) throw std::runtime_error("cannot read " + path);
  gzbuffer(Gz(gz_), 256 * 1024);
}

RecordLineReader::~RecordLineReader() {
  if (gz_ != nullptr) gzclose(Gz(gz_));
}

bool RecordLineReader::Fill() {
  if (eof_) return false;
  buffer_.erase(0, pos_);
  pos_ = 0;
  const std::size_t old = buffer_.size();
  buffer_.resize(old + kChunk);
  const int n = gzread(Gz(gz_), buffer_.data() + old, static_cast<unsigned>(kChunk));
  if (n < 0) throw std::runtime_error(path_ + ": " + GzError(gz_));
  buffer_.resize(old + static_cast<std::size_t>(n));
  if (n == 0) {
    eof_ = true;
    // A gzip stream that stops before its end is reported at the end of the data.
    int code = Z_OK;
    gzerror(Gz(gz_), &code);
    if (code != Z_OK) throw std::runtime_error(path_ + ": " + GzError(gz_));
    return false;
  }
  return true;
}

bool RecordLineReader::Next(std::string& line) {
  for (;;) {
    const std::size_t nl = buffer_.find('\n', pos_);
    if (nl != std::string::npos) {
      line.assign(buffer_, pos_, nl - pos_);
      pos_ = nl + 1;
      return true;
    }
    if (!Fill()) {
      if (pos_ >= buffer_.size()) return false;
      line.assign(buffer_, pos_, std::string::npos);  // a last line without '\n'
      pos_ = buffer_.size();
      return true;
    }
  }
}

}  // namespace hpp
