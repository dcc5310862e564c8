#include "core/record/block_codec.h"

#include <zstd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "core/record/record_format.h"
#include "core/record/recording.h"

namespace tendril::record {
namespace {

using record_format::kCarrotRecord;
using record_format::kCycleRecord;
using record_format::kEstimateRecord;
using record_format::kTableRecord;
// The record types whose payloads go column by column: those that may come every cycle
// (cycles; estimates and carrots in runs with an estimator or the guide; obstacle tables while
// an obstacle other than a sphere moves).
constexpr unsigned char kMatrixTypes[kMatrices] = {kCycleRecord, kTableRecord, kCarrotRecord,
                                                   kEstimateRecord};
constexpr size_t kFraming = 1 + 4 + 4;  // type, length, CRC around each payload
// Before the rearranged records: per matrix u32 k, u32 L (its records and their payload
// length), then f64 dt (the step of the cycles' q prediction; 0: none).
constexpr size_t kPlainHead = 8 * kMatrices + 8;

uint32_t Le32(const unsigned char* p) {
  return p[0] | p[1] << 8 | p[2] << 16 | static_cast<uint32_t>(p[3]) << 24;
}
void Put32(unsigned char* p, uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<unsigned char>(v >> (8 * i));
}
uint64_t Le64(const unsigned char* p) {
  uint64_t v;
  std::memcpy(&v, p, 8);
  return v;
}
void Put64(unsigned char* p, uint64_t v) { std::memcpy(p, &v, 8); }
double AsDouble(uint64_t b) {
  double d;
  std::memcpy(&d, &b, 8);
  return d;
}
uint64_t Bits(double d) {
  uint64_t b;
  std::memcpy(&b, &d, 8);
  return b;
}
size_t Le16(const unsigned char* p) { return static_cast<size_t>(p[0] | p[1] << 8); }

// Where the f64 numbers of a payload of length `len` are (docs/CONVENTIONS.md, Recordings):
// a cycle's time, n q, n qdot, tip, target, m spheres (centre, radius), w and min_rho; an
// estimate's and a carrot's; a table's time and each obstacle's 20 numbers. False when `p` is not
// laid out so (its bytes are then kept as they are). q_count: the cycle's n (its q are words 1..n,
// qdot n+1..2n).
bool LayoutOf(unsigned char type, const unsigned char* p, size_t len, std::vector<size_t>* words,
              size_t* q_count) {
  words->clear();
  *q_count = 0;
  if (len < 10) return false;
  const size_t n = Le16(p + 8);
  words->push_back(0);  // time
  if (type == kCycleRecord) {
    const size_t at_m = 10 + 16 * n + 48;
    if (at_m + 2 > len) return false;
    const size_t m = Le16(p + at_m);
    if (len != at_m + 2 + 32 * m + 16 + 5) return false;
    for (size_t i = 0; i < 2 * n + 6; ++i) words->push_back(10 + 8 * i);
    for (size_t i = 0; i < 4 * m + 2; ++i) words->push_back(at_m + 2 + 8 * i);
    *q_count = n;
    return true;
  }
  if (type == kEstimateRecord) {  // n q, innovation, disagreement, sigma, u8 mismatch
    if (len != 10 + 8 * n + 40 + 1) return false;
    for (size_t i = 0; i < n + 5; ++i) words->push_back(10 + 8 * i);
    return true;
  }
  if (type == kCarrotRecord) {  // tip, n q, u8 at the end, the goal's tip
    if (len != 10 + 24 + 8 * n + 1 + 24) return false;
    for (size_t i = 0; i < 3 + n; ++i) words->push_back(10 + 8 * i);
    for (size_t i = 0; i < 3; ++i) words->push_back(10 + 24 + 8 * n + 1 + 8 * i);
    return true;
  }
  size_t at = 10;  // a table; per obstacle: i32 id, u8 kind, u8 held, 20 f64, string
  for (size_t i = 0; i < n; ++i) {
    if (len - at < 6 + 160 + 4) return false;
    for (size_t j = 0; j < 20; ++j) words->push_back(at + 6 + 8 * j);
    at += 6 + 160;
    const size_t s = Le32(p + at);
    if (len - at - 4 < s) return false;
    at += 4 + s;
  }
  return at == len;
}

// The q prediction's step: the first two cycles' time difference to 6 digits (the scenario's
// dt, as the simulation adds it), 0 when there is none.
double PredictionStep(const unsigned char* first, const unsigned char* second) {
  const double d = AsDouble(Le64(second)) - AsDouble(Le64(first));
  if (!std::isfinite(d) || !(d > 0)) return 0;
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", d);
  return std::strtod(text, nullptr);
}

// The prediction of word `w` (at words[w]) of row `r` from the rows before it (rows hold the
// original numbers): a q from the last q and qdot (q + qdot dt, exact for a simulated plant),
// the other numbers from the last two (linear extrapolation), as u64.
uint64_t Prediction(const unsigned char* rows, size_t len, size_t r,
                    const std::vector<size_t>& words, size_t q_count, size_t w, double dt) {
  if (r == 0) return 0;
  const size_t off = words[w];
  const unsigned char* prev = rows + (r - 1) * len;
  if (dt > 0 && w >= 1 && w <= q_count) {
    const double q = AsDouble(Le64(prev + off));
    const double qdot = AsDouble(Le64(prev + words[w + q_count]));
    return Bits(q + qdot * dt);
  }
  const uint64_t a = Le64(prev + off);
  if (r == 1) return a;
  const uint64_t b = Le64(rows + (r - 2) * len + off);
  return 2 * a - b;
}

// The index in kMatrixTypes of a record that goes to a matrix whose length is `len` (set from
// the first such record), or kMatrices.
size_t MatrixOf(unsigned char type, size_t l, const size_t* len, const size_t* k) {
  for (size_t m = 0; m < kMatrices; ++m) {
    if (type == kMatrixTypes[m] && (k[m] == 0 || l == len[m])) return m;
  }
  return kMatrices;
}

}  // namespace

BlockEncoder::BlockEncoder() : cctx_(ZSTD_createCCtx()) {
  // A block's bytes with room for its last record: no allocation for blocks of usual records.
  plain_.reserve(kBlockBytes + kPlainHead + 64 * 1024);
  rows_.reserve(kBlockBytes);
  residual_.reserve(kBlockBytes);
}
BlockEncoder::~BlockEncoder() { ZSTD_freeCCtx(cctx_); }

bool BlockEncoder::Encode(const unsigned char* raw, size_t n, long long cycles,
                          std::vector<unsigned char>* out) {
  if (!cctx_) return false;
  // Per matrix type, the records of the first one's length go to it; the rest stays in order.
  size_t k[kMatrices] = {}, len[kMatrices] = {};
  const unsigned char* first[kMatrices][2] = {};
  for (size_t at = 0; at + kFraming <= n;) {
    const size_t l = Le32(raw + at + 1);
    const size_t m = MatrixOf(raw[at], l, len, k);
    if (m < kMatrices) {
      if (k[m] < 2) first[m][k[m]] = raw + at + 5;
      len[m] = l;
      ++k[m];
    }
    at += kFraming + l;
  }
  size_t matrix_bytes = 0;
  for (size_t m = 0; m < kMatrices; ++m) matrix_bytes += k[m] * len[m];
  const double dt = k[0] > 1 && len[0] >= 8 ? PredictionStep(first[0][0], first[0][1]) : 0;
  plain_.resize(kPlainHead + n);
  unsigned char* head = plain_.data();
  for (size_t m = 0; m < kMatrices; ++m) {
    Put32(head + 8 * m, static_cast<uint32_t>(k[m]));
    Put32(head + 8 * m + 4, static_cast<uint32_t>(len[m]));
  }
  Put64(head + 8 * kMatrices, Bits(dt));
  // The matrices' payloads row by row into rows_, the rest after the matrices' space; then
  // each matrix column by column (its numbers as residuals) into its place.
  unsigned char* rest = head + kPlainHead + matrix_bytes;
  rows_.resize(matrix_bytes);
  size_t row[kMatrices] = {}, base[kMatrices] = {};
  for (size_t m = 1; m < kMatrices; ++m) base[m] = base[m - 1] + k[m - 1] * len[m - 1];
  for (size_t at = 0; at + kFraming <= n;) {
    const size_t l = Le32(raw + at + 1);
    const unsigned char* p = raw + at + 5;
    const size_t m = MatrixOf(raw[at], l, len, k);
    if (m < kMatrices) {
      std::memcpy(&rows_[base[m] + row[m] * l], p, l);
      ++row[m];
      std::memcpy(rest, raw + at, 5);
      std::memcpy(rest + 5, p + l, 4);
      rest += kFraming;
    } else {
      std::memcpy(rest, raw + at, kFraming + l);
      rest += kFraming + l;
    }
    at += kFraming + l;
  }
  residual_.assign(rows_.begin(), rows_.end());
  for (size_t m = 0; m < kMatrices; ++m) {
    const unsigned char* rows = rows_.data() + base[m];
    unsigned char* res = residual_.data() + base[m];
    size_t q_count = 0;
    if (k[m] > 0 && LayoutOf(kMatrixTypes[m], rows, len[m], &words_, &q_count)) {
      for (size_t r = 0; r < k[m]; ++r) {
        for (size_t w = 0; w < words_.size(); ++w) {
          const size_t off = r * len[m] + words_[w];
          Put64(res + off, Le64(rows + off) - Prediction(rows, len[m], r, words_, q_count, w, dt));
        }
      }
    }
    unsigned char* matrix = head + kPlainHead + base[m];
    for (size_t b = 0; b < len[m]; ++b) {
      for (size_t r = 0; r < k[m]; ++r) matrix[b * k[m] + r] = res[r * len[m] + b];
    }
  }
  const size_t plain_size = static_cast<size_t>(rest - head);
  const size_t bound = ZSTD_compressBound(plain_size);
  out->resize(kBlockHeaderBytes + bound);
  const size_t z = ZSTD_compressCCtx(cctx_, out->data() + kBlockHeaderBytes, bound, head,
                                     plain_size, kZstdLevel);
  if (ZSTD_isError(z)) return false;
  out->resize(kBlockHeaderBytes + z);
  unsigned char* h = out->data();
  Put32(h, kBlockMagic);
  Put32(h + 4, static_cast<uint32_t>(z));
  Put32(h + 8, static_cast<uint32_t>(n));
  Put32(h + 12, static_cast<uint32_t>(cycles));
  Put32(h + 16, Crc32(raw, n));
  Put32(h + 20, Crc32(h, 20));
  return true;
}

BlockDecoder::BlockDecoder() : dctx_(ZSTD_createDCtx()) {}
BlockDecoder::~BlockDecoder() { ZSTD_freeDCtx(dctx_); }

BlockStatus BlockDecoder::Decode(const unsigned char* p, size_t avail,
                                 std::vector<unsigned char>* raw, size_t* size, std::string* why) {
  if (avail < kBlockHeaderBytes) return BlockStatus::kCut;
  if (Le32(p) != kBlockMagic || Le32(p + 20) != Crc32(p, 20)) {
    *why = "bad block header";
    return BlockStatus::kCorrupt;
  }
  const size_t z = Le32(p + 4), n = Le32(p + 8);
  if (n > kMaxBlockRawBytes || z > ZSTD_compressBound(n + kPlainHead)) {
    *why = "impossible block size";
    return BlockStatus::kCorrupt;
  }
  if (avail - kBlockHeaderBytes < z) return BlockStatus::kCut;
  *size = kBlockHeaderBytes + z;
  if (!dctx_) {
    *why = "no zstd context";
    return BlockStatus::kCorrupt;
  }
  // The frame says how large it decompresses: checked before anything is allocated for it.
  if (ZSTD_getFrameContentSize(p + kBlockHeaderBytes, z) != kPlainHead + n) {
    *why = "zstd frame of another size";
    return BlockStatus::kCorrupt;
  }
  plain_.resize(kPlainHead + n);
  const size_t got =
      ZSTD_decompressDCtx(dctx_, plain_.data(), plain_.size(), p + kBlockHeaderBytes, z);
  if (ZSTD_isError(got) || got != plain_.size()) {
    *why = ZSTD_isError(got) ? std::string("zstd: ") + ZSTD_getErrorName(got)
                             : std::string("decompresses to the wrong size");
    return BlockStatus::kCorrupt;
  }
  const unsigned char* head = plain_.data();
  size_t k[kMatrices], len[kMatrices], base[kMatrices];
  size_t matrix_bytes = 0, framings = 0;
  for (size_t m = 0; m < kMatrices; ++m) {
    k[m] = Le32(head + 8 * m);
    len[m] = Le32(head + 8 * m + 4);
    // The matrices and their records' framings must fit in the n raw bytes.
    if (k[m] > n / kFraming || (k[m] > 0 && len[m] > n / k[m])) {
      *why = "bad block layout";
      return BlockStatus::kCorrupt;
    }
    base[m] = matrix_bytes;
    matrix_bytes += k[m] * len[m];
    framings += k[m] * kFraming;
    if (matrix_bytes > n || framings > n - matrix_bytes) {
      *why = "bad block layout";
      return BlockStatus::kCorrupt;
    }
  }
  const double dt = AsDouble(Le64(head + 8 * kMatrices));
  const unsigned char* rest = head + kPlainHead + matrix_bytes;
  const unsigned char* rest_end = head + plain_.size();
  // Rows back from the columns, then the numbers from their residuals in row order.
  rows_.resize(matrix_bytes);
  for (size_t m = 0; m < kMatrices; ++m) {
    const unsigned char* matrix = head + kPlainHead + base[m];
    unsigned char* rows = rows_.data() + base[m];
    for (size_t b = 0; b < len[m]; ++b) {
      for (size_t r = 0; r < k[m]; ++r) rows[r * len[m] + b] = matrix[b * k[m] + r];
    }
    size_t q_count = 0;
    if (k[m] > 0 && LayoutOf(kMatrixTypes[m], rows, len[m], &words_, &q_count)) {
      for (size_t r = 0; r < k[m]; ++r) {
        for (size_t w = 0; w < words_.size(); ++w) {
          const size_t off = r * len[m] + words_[w];
          Put64(rows + off, Le64(rows + off) + Prediction(rows, len[m], r, words_, q_count, w, dt));
        }
      }
    }
  }
  // The records in order: the matrices' payloads back in their framings.
  raw->resize(n);
  unsigned char* out = raw->data();
  const unsigned char* out_end = out + n;
  size_t row[kMatrices] = {};
  while (rest < rest_end) {
    if (rest_end - rest < static_cast<std::ptrdiff_t>(kFraming)) break;
    const size_t l = Le32(rest + 1);
    size_t m = kMatrices;
    for (size_t i = 0; i < kMatrices; ++i) {
      if (rest[0] == kMatrixTypes[i] && l == len[i] && row[i] < k[i]) m = i;
    }
    const size_t body = m < kMatrices ? 0 : l;
    if (static_cast<size_t>(rest_end - rest) - kFraming < body ||
        static_cast<size_t>(out_end - out) < kFraming + l) {
      break;
    }
    std::memcpy(out, rest, 5);
    std::memcpy(out + 5, m < kMatrices ? &rows_[base[m] + row[m] * l] : rest + 5, l);
    std::memcpy(out + 5 + l, rest + 5 + body, 4);
    if (m < kMatrices) ++row[m];
    out += kFraming + l;
    rest += kFraming + body;
  }
  bool all_rows = true;
  for (size_t m = 0; m < kMatrices; ++m) all_rows = all_rows && row[m] == k[m];
  if (rest != rest_end || out != out_end || !all_rows) {
    *why = "bad block layout";
    return BlockStatus::kCorrupt;
  }
  if (Crc32(raw->data(), n) != Le32(p + 16)) {
    *why = "fails its checksum";
    return BlockStatus::kCorrupt;
  }
  return BlockStatus::kOk;
}

}  // namespace tendril::record
