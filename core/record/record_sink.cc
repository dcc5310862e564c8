#include "core/record/record_sink.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "core/record/block_codec.h"

namespace tendril {
namespace {

constexpr size_t kBufferBytes = 64 * 1024;

uint32_t Le32(const unsigned char* p) {
  return p[0] | p[1] << 8 | p[2] << 16 | static_cast<uint32_t>(p[3]) << 24;
}

}  // namespace

RecordSink::RecordSink() = default;
RecordSink::~RecordSink() { Close(); }

bool RecordSink::Open(const std::string& path, std::string* error, RecordingFormat format) {
  Close();
  compressed_ = format == RecordingFormat::kCompressed;
  block_.clear();
  block_cycles_ = 0;
  if (compressed_ && !encoder_) {
    encoder_ = std::make_unique<record::BlockEncoder>();
    block_.reserve(record::kBlockBytes + 64 * 1024);
    encoded_.reserve(record::kBlockBytes / 2);
  }
  path_ = path;
  reason_.clear();
  failed_ = false;
  cycles_in_file_ = 0;
  durable_bytes_ = 0;
  buffered_cycles_ = 0;
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    if (error) *error = path + ": cannot create recording: " + std::strerror(errno);
    return false;
  }
  buf_.clear();
  buf_.reserve(kBufferBytes);
  return true;
}

bool RecordSink::WriteAll(const unsigned char* data, size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd_, data, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      Fail(w < 0 ? std::strerror(errno) : "the disk took no more bytes");
      return false;
    }
    data += w;
    n -= static_cast<size_t>(w);
  }
  return true;
}

bool RecordSink::WriteHeader(const void* data, size_t n) {
  if (fd_ < 0 || failed()) return false;
  if (!WriteAll(static_cast<const unsigned char*>(data), n)) return false;
  durable_bytes_ += static_cast<long long>(n);
  return true;
}

void RecordSink::WriteRecords(const void* data, size_t n, long long cycles) {
  if (fd_ < 0 || failed()) return;
  const auto* p = static_cast<const unsigned char*>(data);
  if (compressed_) {
    AddToBlocks(p, n);
    return;
  }
  if (buf_.size() + n > buf_.capacity()) Flush();
  if (failed()) return;
  if (n > buf_.capacity()) {  // larger than the buffer: straight to the file
    if (!WriteAll(p, n)) return;
    durable_bytes_ += static_cast<long long>(n);
    cycles_in_file_.fetch_add(cycles, std::memory_order_release);
    return;
  }
  buf_.insert(buf_.end(), p, p + n);
  buffered_cycles_ += cycles;
}

void RecordSink::AddToBlocks(const unsigned char* p, size_t n) {
  // Record by record: a block ends after its kBlockCycles-th cycle record, wherever the
  // caller's writes begin and end.
  for (size_t at = 0; at + 5 <= n && !failed();) {
    const size_t end = std::min(n, at + 1 + 4 + Le32(p + at + 1) + 4);
    block_.insert(block_.end(), p + at, p + end);
    if (p[at] == 1) ++block_cycles_;
    at = end;
    if (block_cycles_ >= record::kBlockCycles || block_.size() >= record::kBlockBytes) {
      WriteBlock();
    }
  }
}

void RecordSink::WriteBlock() {
  if (block_.empty() || fd_ < 0 || failed()) return;
  if (!encoder_->Encode(block_.data(), block_.size(), block_cycles_, &encoded_)) {
    Fail("the block could not be compressed (zstd)");
    return;
  }
  if (!WriteAll(encoded_.data(), encoded_.size())) return;
  durable_bytes_ += static_cast<long long>(encoded_.size());
  cycles_in_file_.fetch_add(block_cycles_, std::memory_order_release);
  block_.clear();
  block_cycles_ = 0;
}

void RecordSink::Flush() {
  if (fd_ < 0 || failed()) return;
  if (!buf_.empty()) {
    if (!WriteAll(buf_.data(), buf_.size())) return;
    durable_bytes_ += static_cast<long long>(buf_.size());
    cycles_in_file_.fetch_add(buffered_cycles_, std::memory_order_release);
    buf_.clear();
    buffered_cycles_ = 0;
  }
  // A file whose folder was removed takes writes still, into nothing: its last link is gone.
  struct stat st {};
  if (::fstat(fd_, &st) == 0 && st.st_nlink == 0) Fail("the file was deleted (or its folder)");
}

void RecordSink::Close() {
  if (fd_ < 0) return;
  WriteBlock();
  Flush();
  if (fd_ < 0) return;  // Flush failed and closed it
  if (::close(fd_) != 0 && !failed()) {
    fd_ = -1;
    reason_ = std::strerror(errno);
    failed_.store(true, std::memory_order_release);
    return;
  }
  fd_ = -1;
}

void RecordSink::Fail(const std::string& why) {
  reason_ = why;
  // What reached the file: everything up to durable_bytes_, and maybe part of the write that
  // failed. Whole records in that part are kept; the file ends at the last of them.
  long long keep = durable_bytes_;
  long long cycles = cycles_in_file_.load(std::memory_order_relaxed);
  struct stat st {};
  // Compressed, a block written in part is cut off whole (buf_ is empty then).
  if (::fstat(fd_, &st) == 0 && st.st_size > keep && !buf_.empty()) {
    // The bytes after durable_bytes_ were buf_'s first ones (a failed direct write keeps the
    // durable size: its record may be cut anywhere).
    const long long have = std::min<long long>(st.st_size - keep, buf_.size());
    size_t at = 0;
    while (at + 5 <= static_cast<size_t>(have)) {
      const size_t end = at + 1 + 4 + Le32(&buf_[at + 1]) + 4;
      if (end > static_cast<size_t>(have)) break;
      if (buf_[at] == 1) ++cycles;
      at = end;
    }
    keep += static_cast<long long>(at);
  }
  if (::ftruncate(fd_, keep) != 0) {
    reason_ += std::string("; could not cut the file back to its last whole record: ") +
               std::strerror(errno);
  }
  ::close(fd_);
  fd_ = -1;
  buf_.clear();
  buffered_cycles_ = 0;
  block_.clear();
  block_cycles_ = 0;
  cycles_in_file_.store(cycles, std::memory_order_release);
  failed_.store(true, std::memory_order_release);
}

void FormatRecordingFailure(const RecordSink& sink, long long cycles_run, char* out, size_t n) {
  const long long held = sink.cycles_in_file();
  const char* p = sink.path().c_str();
  if (held > 0) {
    std::snprintf(out, n, "recording %s: %s after %lld cycles (%s holds cycles 0-%lld)", p,
                  sink.reason().c_str(), cycles_run, p, held - 1);
  } else {
    std::snprintf(out, n, "recording %s: %s after %lld cycles (%s holds no cycles)", p,
                  sink.reason().c_str(), cycles_run, p);
  }
}

std::string DescribeRecordingFailure(const RecordSink& sink, long long cycles_run) {
  char buf[1024];
  FormatRecordingFailure(sink, cycles_run, buf, sizeof buf);
  return buf;
}

}  // namespace tendril
