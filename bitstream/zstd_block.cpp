#include "bitstream/zstd_block.h"

#include <zstd.h>

namespace ltmc {

std::vector<uint8_t> zstd_compress_block(const std::vector<uint8_t>& data, int level) {
  std::vector<uint8_t> out(ZSTD_compressBound(data.size()));
  ZSTD_CCtx* cctx = ZSTD_createCCtx();
  ZSTD_CCtx_setParameter(cctx, ZSTD_c_compressionLevel, level);
  ZSTD_CCtx_setParameter(cctx, ZSTD_c_contentSizeFlag, 1);
  ZSTD_CCtx_setParameter(cctx, ZSTD_c_checksumFlag, 0);  // chunks carry a CRC-32C already
  size_t n = ZSTD_compress2(cctx, out.data(), out.size(), data.data(), data.size());
  ZSTD_freeCCtx(cctx);
  if (ZSTD_isError(n)) return {};  // cannot happen with a bound-sized buffer
  out.resize(n);
  return out;
}

bool zstd_block_content_size(const uint8_t* data, size_t size, uint64_t& content_size) {
  const unsigned long long content = ZSTD_getFrameContentSize(data, size);
  if (content == ZSTD_CONTENTSIZE_UNKNOWN || content == ZSTD_CONTENTSIZE_ERROR) return false;
  content_size = content;
  return true;
}

bool zstd_decompress_block(const uint8_t* data, size_t size, size_t max_output, std::vector<uint8_t>& out,
                           std::string& error) {
  out.clear();
  // A zstd frame proper: zstd would also take a skippable frame, as an empty one (spec §1).
  if (size < 4 || (uint32_t(data[0]) | uint32_t(data[1]) << 8 | uint32_t(data[2]) << 16 | uint32_t(data[3]) << 24) !=
                      ZSTD_MAGICNUMBER) {
    error = "not a zstd frame";
    return false;
  }
  size_t frame_size = ZSTD_findFrameCompressedSize(data, size);
  if (ZSTD_isError(frame_size)) {
    error = "damaged zstd block";
    return false;
  }
  if (frame_size != size) {
    error = "bytes after the zstd block";
    return false;
  }
  unsigned long long content = ZSTD_getFrameContentSize(data, size);
  if (content == ZSTD_CONTENTSIZE_UNKNOWN || content == ZSTD_CONTENTSIZE_ERROR) {
    error = "zstd block without a content size";
    return false;
  }
  if (content > max_output) {
    error = "zstd block larger than the format allows";
    return false;
  }
  out.resize(static_cast<size_t>(content));
  size_t n = ZSTD_decompress(out.data(), out.size(), data, size);
  if (ZSTD_isError(n) || n != content) {
    error = "damaged zstd block";
    out.clear();
    return false;
  }
  return true;
}

}  // namespace ltmc
