#include "core/record/block_codec.h"

#include <zstd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "core/record/recording.h"

namespace tendril::record {
namespace {

constexpr unsigned char kCycleType = 1;
constexpr size_t kFraming = 1 + 4 + 4;  // type, length, CRC around each payload
// Before the rearranged records: u32 k, u32 L (the matrix's records and their payload length),
// f64 dt (the step of the q prediction; 0: none).
constexpr size_t kPlainHead = 16;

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

// Where the f64 numbers of a cycle payload of length `len` are (docs/CONVENTIONS.md,
// Recordings, record type 1): time, n q, n qdot, tip, target, m spheres (centre, radius), w,
// min_rho. False when `p` is not laid out so (its bytes are then kept as they are).
struct CycleLayout {
  size_t n = 0;      // actuators
  size_t words = 0;  // f64 numbers
  size_t Offset(size_t w) const {
    if (w == 0) return 0;                               // time
    if (w <= 2 * n + 6) return 10 + 8 * (w - 1);        // q, qdot, tip, target
    return 10 + 16 * n + 48 + 2 + 8 * (w - 2 * n - 7);  // spheres, w, min_rho
  }
  bool IsQ(size_t w) const { return w >= 1 && w <= n; }
};

bool LayoutOf(const unsigned char* p, size_t len, CycleLayout* out) {
  if (len < 10) return false;
  const size_t n = p[8] | p[9] << 8;
  const size_t at_m = 10 + 16 * n + 48;
  if (at_m + 2 > len) return false;
  const size_t m = p[at_m] | p[at_m + 1] << 8;
  if (len != at_m + 2 + 32 * m + 16 + 5) return false;
  out->n = n;
  out->words = 1 + 2 * n + 6 + 4 * m + 2;
  return true;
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

// The residual of word `w` of row `r` against its prediction from the rows before it (rows
// hold the original numbers): q from the last q and qdot (q + qdot dt, exact for a simulated
// plant), the other numbers from the last two (linear extrapolation), as u64 differences.
uint64_t Prediction(const unsigned char* rows, size_t len, size_t r, const CycleLayout& lay,
                    size_t w, double dt) {
  const size_t off = lay.Offset(w);
  if (r == 0) return 0;
  const unsigned char* prev = rows + (r - 1) * len;
  if (dt > 0 && lay.IsQ(w)) {
    const double q = AsDouble(Le64(prev + off));
    const double qdot = AsDouble(Le64(prev + lay.Offset(w + lay.n)));
    return Bits(q + qdot * dt);
  }
  const uint64_t a = Le64(prev + off);
  if (r == 1) return a;
  const uint64_t b = Le64(rows + (r - 2) * len + off);
  return 2 * a - b;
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
  // The cycle records of the first one's length go to the matrix, the rest stays in order.
  size_t k = 0, len = 0;
  const unsigned char* first[2] = {nullptr, nullptr};
  for (size_t at = 0; at + kFraming <= n;) {
    const size_t l = Le32(raw + at + 1);
    if (raw[at] == kCycleType && (k == 0 || l == len)) {
      if (k < 2) first[k] = raw + at + 5;
      len = l;
      ++k;
    }
    at += kFraming + l;
  }
  CycleLayout lay;
  const bool words = k > 0 && LayoutOf(first[0], len, &lay);
  const double dt = words && k > 1 ? PredictionStep(first[0], first[1]) : 0;
  plain_.resize(kPlainHead + n);
  unsigned char* head = plain_.data();
  Put32(head, static_cast<uint32_t>(k));
  Put32(head + 4, static_cast<uint32_t>(len));
  Put64(head + 8, Bits(dt));
  // The matrix row by row first (its numbers as residuals), in the space the rest will take;
  // the rest after it; then the matrix column by column into its place.
  unsigned char* rest = head + kPlainHead + k * len;
  std::vector<unsigned char>& rows = rows_;
  rows.resize(k * len);
  size_t r = 0;
  for (size_t at = 0; at + kFraming <= n;) {
    const size_t l = Le32(raw + at + 1);
    const unsigned char* p = raw + at + 5;
    if (raw[at] == kCycleType && l == len && r < k) {
      std::memcpy(&rows[r * len], p, len);
      ++r;
      std::memcpy(rest, raw + at, 5);
      std::memcpy(rest + 5, p + l, 4);
      rest += kFraming;
    } else {
      std::memcpy(rest, raw + at, kFraming + l);
      rest += kFraming + l;
    }
    at += kFraming + l;
  }
  unsigned char* matrix = head + kPlainHead;
  // Residuals of the original numbers (rows_ stays as it is).
  residual_.assign(rows.begin(), rows.end());
  if (words) {
    for (size_t row = 0; row < k; ++row) {
      for (size_t w = 0; w < lay.words; ++w) {
        const size_t off = lay.Offset(w);
        const uint64_t x = Le64(&rows[row * len + off]);
        Put64(&residual_[row * len + off], x - Prediction(rows.data(), len, row, lay, w, dt));
      }
    }
  }
  for (size_t b = 0; b < len; ++b) {
    for (size_t row = 0; row < k; ++row) matrix[b * k + row] = residual_[row * len + b];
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
  plain_.resize(kPlainHead + n);
  const size_t got =
      ZSTD_decompressDCtx(dctx_, plain_.data(), plain_.size(), p + kBlockHeaderBytes, z);
  if (ZSTD_isError(got) || got != plain_.size()) {
    *why = ZSTD_isError(got) ? std::string("zstd: ") + ZSTD_getErrorName(got)
                             : std::string("decompresses to the wrong size");
    return BlockStatus::kCorrupt;
  }
  const unsigned char* head = plain_.data();
  const size_t k = Le32(head), len = Le32(head + 4);
  const double dt = AsDouble(Le64(head + 8));
  // The matrix and k framings must fit in the n raw bytes.
  if (k > n / kFraming || (k > 0 && len > (n - k * kFraming) / k)) {
    *why = "bad block layout";
    return BlockStatus::kCorrupt;
  }
  const unsigned char* matrix = head + kPlainHead;
  const unsigned char* rest = matrix + k * len;
  const unsigned char* rest_end = head + plain_.size();
  // Rows back from the columns, then the numbers from their residuals in row order.
  std::vector<unsigned char>& rows = rows_;
  rows.resize(k * len);
  for (size_t b = 0; b < len; ++b) {
    for (size_t row = 0; row < k; ++row) rows[row * len + b] = matrix[b * k + row];
  }
  CycleLayout lay;
  if (k > 0 && LayoutOf(rows.data(), len, &lay)) {
    for (size_t row = 0; row < k; ++row) {
      for (size_t w = 0; w < lay.words; ++w) {
        const size_t off = lay.Offset(w);
        const uint64_t res = Le64(&rows[row * len + off]);
        Put64(&rows[row * len + off], res + Prediction(rows.data(), len, row, lay, w, dt));
      }
    }
  }
  // The records in order: the matrix's payloads back in their framings.
  raw->resize(n);
  unsigned char* out = raw->data();
  const unsigned char* out_end = out + n;
  size_t row = 0;
  while (rest < rest_end) {
    if (rest_end - rest < static_cast<std::ptrdiff_t>(kFraming)) break;
    const size_t l = Le32(rest + 1);
    const bool in_matrix = rest[0] == kCycleType && l == len && row < k;
    const size_t body = in_matrix ? 0 : l;
    if (static_cast<size_t>(rest_end - rest) - kFraming < body ||
        static_cast<size_t>(out_end - out) < kFraming + l) {
      break;
    }
    std::memcpy(out, rest, 5);
    std::memcpy(out + 5, in_matrix ? &rows[row * len] : rest + 5, l);
    std::memcpy(out + 5 + l, rest + 5 + body, 4);
    row += in_matrix;
    out += kFraming + l;
    rest += kFraming + body;
  }
  if (rest != rest_end || out != out_end || row != k) {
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
