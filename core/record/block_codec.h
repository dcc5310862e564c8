// The compressed body of a version 3 recording (docs/CONVENTIONS.md, Recordings: blocks): a
// sequence of independently decodable blocks, each holding whole records (framed as in
// version 2: [u8 type][u32 length][payload][u32 CRC]) compressed with zstd.
//
// Block: [u32 "TBLK"][u32 compressed size][u32 raw size][u32 cycle records][u32 CRC-32 of the
// raw bytes][u32 CRC-32 of the 20 header bytes before it][compressed bytes: one zstd frame].
// Before zstd the raw records are rearranged (BlockEncoder), losslessly: the payloads of the
// block's cycle records of one length, and so of its obstacle tables, carrots and estimates, go
// column by column, their numbers as differences to a prediction, which makes them small. The
// encoding depends on the records alone, so the same records give the same bytes (byte-identical
// recordings run to run).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

struct ZSTD_CCtx_s;
struct ZSTD_DCtx_s;

namespace tendril::record {

inline constexpr size_t kBlockHeaderBytes = 24;
inline constexpr unsigned kBlockMagic = 0x4B4C4254;  // "TBLK" little-endian
// A block ends after this many cycle records or once its raw bytes reach kBlockBytes (and at
// close): 0.25 s of cycles at 1 kHz, by record count so that the file is deterministic.
inline constexpr long long kBlockCycles = 250;
inline constexpr size_t kBlockBytes = size_t{1} << 20;
// The largest raw block a reader accepts (a record is at most 16 MiB).
inline constexpr size_t kMaxBlockRawBytes = size_t{64} << 20;
inline constexpr int kZstdLevel = 3;
// Record types whose payloads a block keeps column by column (cycles, obstacle tables, guide
// carrots, estimates).
inline constexpr size_t kMatrices = 4;

// Compresses blocks; owns its zstd context and buffers (sized at construction, reused).
class BlockEncoder {
 public:
  BlockEncoder();
  ~BlockEncoder();
  BlockEncoder(const BlockEncoder&) = delete;
  BlockEncoder& operator=(const BlockEncoder&) = delete;
  // The whole block (header and compressed bytes) of `n` raw bytes of whole records, `cycles`
  // of them cycle records, into *out. False if zstd failed.
  bool Encode(const unsigned char* raw, size_t n, long long cycles,
              std::vector<unsigned char>* out);

 private:
  ZSTD_CCtx_s* cctx_ = nullptr;
  std::vector<unsigned char> plain_;     // the rearranged records, before zstd
  std::vector<unsigned char> rows_;      // the matrix's payloads, row by row
  std::vector<unsigned char> residual_;  // and as residuals
  std::vector<size_t> words_;            // where a payload's f64 numbers are
};

enum class BlockStatus {
  kOk,       // *raw holds the block's records
  kCut,      // the file ends inside the block (a crash, a kill or a full disk)
  kCorrupt,  // the block's header, compressed bytes or checksum are wrong (*why says which)
};

// Decodes the block at `p` (`avail` bytes to the end of the file) into *raw; *size is the
// block's size in the file and *cycles its cycle count (kOk only).
class BlockDecoder {
 public:
  BlockDecoder();
  ~BlockDecoder();
  BlockDecoder(const BlockDecoder&) = delete;
  BlockDecoder& operator=(const BlockDecoder&) = delete;
  BlockStatus Decode(const unsigned char* p, size_t avail, std::vector<unsigned char>* raw,
                     size_t* size, std::string* why);

 private:
  ZSTD_DCtx_s* dctx_ = nullptr;
  std::vector<unsigned char> plain_;
  std::vector<unsigned char> rows_;
  std::vector<size_t> words_;
};

}  // namespace tendril::record
