// The byte side of a recording (docs/CONVENTIONS.md, Recordings: failures): the file a
// RecordingWriter's records go to, every write, flush and close checked. On the first failure
// (disk full, I/O error, file size limit, folder removed) the sink cuts the file back to its last
// whole record, closes it and keeps the reason and the number of cycles the file holds; later
// writes are dropped. Knows the record framing ([u8 type][u32 length][payload][u32 CRC]) only to
// find that last whole record. Not thread-safe: the writer serialises calls.
//
// Compressed (version 3), the records go into blocks (core/record/block_codec.h) of
// record::kBlockCycles cycle records each (fewer at close), and a block is written once whole:
// the file's last whole record is then the last record of its last whole block.
#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <vector>

namespace tendril {

namespace record {
class BlockEncoder;
}

// How the records go into a file (docs/CONVENTIONS.md, Recordings): in zstd blocks (version 3,
// the default) or each as it is (version 2, for tools and tests that look at record bytes).
enum class RecordingFormat { kCompressed, kUncompressed };

class RecordSink {
 public:
  RecordSink();
  ~RecordSink();
  RecordSink(const RecordSink&) = delete;
  RecordSink& operator=(const RecordSink&) = delete;

  // Creates `path`; false with *error naming it.
  bool Open(const std::string& path, std::string* error,
            RecordingFormat format = RecordingFormat::kCompressed);
  bool is_open() const { return fd_ >= 0; }
  // The magic, version and header: false (and failed()) if they could not be written in full.
  bool WriteHeader(const void* data, size_t n);
  // Bytes of whole records (any number of them, never part of one), of which `cycles` are cycle
  // records. Dropped once failed.
  void WriteRecords(const void* data, size_t n, long long cycles);
  // Pushes what is buffered to the OS; a failure here is found and handled like a write's.
  // Compressed, only whole blocks are written: the block being filled waits for its last
  // cycle (or Close), so that block boundaries depend on the records alone.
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
  // Compressed: adds whole records to the block, writing each block once it is full.
  void AddToBlocks(const unsigned char* p, size_t n);
  // Compresses and writes the block being filled (if any).
  void WriteBlock();

  int fd_ = -1;
  std::vector<unsigned char> buf_;  // whole records not yet written; capacity set at Open
  long long buffered_cycles_ = 0;
  std::string path_;
  std::string reason_;
  std::atomic<bool> failed_{false};
  std::atomic<long long> cycles_in_file_{0};  // counted as written (whole records only)
  // The file's size at the last record boundary written in full.
  long long durable_bytes_ = 0;

  bool compressed_ = false;
  std::unique_ptr<record::BlockEncoder> encoder_;  // compressed: made at the first Open
  std::vector<unsigned char> block_;               // whole records of the block being filled
  long long block_cycles_ = 0;
  std::vector<unsigned char> encoded_;  // a block as written
};

// "recording F: <reason> after N cycles (F holds cycles 0-K)": what `run` prints and the GUI's
// banner says; `cycles_run` are the cycles the run had done when the failure was seen.
std::string DescribeRecordingFailure(const RecordSink& sink, long long cycles_run);
// The same into `out` (at most n chars, cut if longer), allocating nothing: for the worker.
void FormatRecordingFailure(const RecordSink& sink, long long cycles_run, char* out, size_t n);

}  // namespace tendril
