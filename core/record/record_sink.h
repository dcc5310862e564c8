// The byte side of a recording (docs/CONVENTIONS.md, Recordings: failures): the file a
// RecordingWriter's records go to, every write, flush and close checked. On the first failure
// (disk full, I/O error, file size limit, folder removed) the sink cuts the file back to its last
// whole record, closes it and keeps the reason and the number of cycles the file holds; later
// writes are dropped. Knows the record framing ([u8 type][u32 length][payload][u32 CRC]) only to
// find that last whole record. Not thread-safe: the writer serialises calls.
#pragma once

#include <atomic>
#include <string>
#include <vector>

namespace tendril {

class RecordSink {
 public:
  RecordSink() = default;
  ~RecordSink() { Close(); }
  RecordSink(const RecordSink&) = delete;
  RecordSink& operator=(const RecordSink&) = delete;

  // Creates `path`; false with *error naming it.
  bool Open(const std::string& path, std::string* error);
  bool is_open() const { return fd_ >= 0; }
  // The magic, version and header: false (and failed()) if they could not be written in full.
  bool WriteHeader(const void* data, size_t n);
  // Bytes of whole records (any number of them, never part of one), of which `cycles` are cycle
  // records. Dropped once failed.
  void WriteRecords(const void* data, size_t n, long long cycles);
  // Pushes what is buffered to the OS; a failure here is found and handled like a write's.
  void Flush();
  // Flushes and closes; a failing close is a failure too.
  void Close();

  // Set once, by the first failure; readable from any thread.
  bool failed() const { return failed_.load(std::memory_order_acquire); }
  // "No space left on device", "File too large", ... (empty until failed()).
  const std::string& reason() const { return reason_; }
  // Whole cycle records in the file: after a failure, what it holds.
  long long cycles_in_file() const { return cycles_in_file_.load(std::memory_order_acquire); }
  const std::string& path() const { return path_; }

 private:
  // Writes `n` bytes to the file; false on the first failure (Fail has run).
  bool WriteAll(const unsigned char* data, size_t n);
  // Cuts the file back to its last whole record and closes it; `why` says what went wrong.
  void Fail(const std::string& why);

  int fd_ = -1;
  std::vector<unsigned char> buf_;  // whole records not yet written; capacity set at Open
  long long buffered_cycles_ = 0;
  std::string path_;
  std::string reason_;
  std::atomic<bool> failed_{false};
  std::atomic<long long> cycles_in_file_{0};  // counted as written (whole records only)
  // The file's size at the last record boundary written in full.
  long long durable_bytes_ = 0;
};

// "recording F: <reason> after N cycles (F holds cycles 0-K)": what `run` prints and the GUI's
// banner says; `cycles_run` are the cycles the run had done when the failure was seen.
std::string DescribeRecordingFailure(const RecordSink& sink, long long cycles_run);
// The same into `out` (at most n chars, cut if longer), allocating nothing: for the worker.
void FormatRecordingFailure(const RecordSink& sink, long long cycles_run, char* out, size_t n);

}  // namespace tendril
