#pragma once
// The files of a run's record: one CSV per topic in RUN/record, either gzip-compressed
// (<topic>.csv.gz, the default; pandas.read_csv and Python's gzip module read it as it is) or
// plain (<topic>.csv, scenario `record: {compress: false}`). RecordFileWriter is what
// Recorder::Write writes through; RecordLineReader reads a record file back in C++ (the study
// table) whichever of the two forms it has.

#include <cstdio>
#include <string>
#include <string_view>

namespace hpp {

// "<topic>.csv.gz" or "<topic>.csv".
std::string RecordFileName(const std::string& topic, bool compressed);
// The file of `topic` in `record_dir`: <topic>.csv.gz when it exists, else <topic>.csv (returned
// even when missing, so that the caller's error names the file it looked for).
std::string FindRecordFile(const std::string& record_dir, const std::string& topic);

// Buffered writer of one record file. gzip `level` 1..9 when `compress`; plain otherwise. The
// gzip stream has no file name and a zero time stamp in its header, so equal text gives equal
// bytes (two lockstep runs can be compared file by file).
class RecordFileWriter {
 public:
  RecordFileWriter(const std::string& path, bool compress, int level);
  RecordFileWriter(const RecordFileWriter&) = delete;
  RecordFileWriter& operator=(const RecordFileWriter&) = delete;
  ~RecordFileWriter();  // closes a file Close() did not (errors are then not reported)

  void Append(std::string_view text);
  // Writes what is buffered and closes; throws std::runtime_error naming the file on failure.
  void Close();

 private:
  void Flush();

  std::string path_;
  std::string buffer_;
  void* gz_ = nullptr;          // gzFile (zlib.h stays out of this header)
  std::FILE* plain_ = nullptr;
};

// Reads the lines of a plain or gzip-compressed file (zlib passes a plain file through).
class RecordLineReader {
 public:
  explicit RecordLineReader(const std::string& path);  // throws std::runtime_error if it cannot open
  RecordLineReader(const RecordLineReader&) = delete;
  RecordLineReader& operator=(const RecordLineReader&) = delete;
  ~RecordLineReader();

  // The next line without its '\n'; false at the end. Throws std::runtime_error on a damaged
  // gzip stream (e.g. a file cut short).
  bool Next(std::string& line);

 private:
  bool Fill();

  std::string path_;
  void* gz_ = nullptr;
  std::string buffer_;
  std::size_t pos_ = 0;
  bool eof_ = false;
};

}  // namespace hpp
