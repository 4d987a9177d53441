#pragma once
// Residuals that are mostly 0 (the residual modes' coefficients: 83 % on horse-gallop at
// kg=0.54) as two zstd blocks, since 1.6 (spec §3.3): a significance mask, a bit per residual,
// then the nonzero ones, the positive ones moved one step towards 0 (1 is sent as 0, −1 as −1).
// zstd's entropy stage codes a literal in no less than a bit, so a 0 in the svarint stream cost
// a bit or more; eight of them in a mask byte cost what their pattern carries. horse-gallop's
// coefficients at kg=0.54: 18.6 -> 17.3 KB, elephant-gallop's at kg=0.84 10.2 -> 8.4 KB.
#include <cstdint>
#include <string>
#include <vector>

#include "bitstream/byte_reader.h"
#include "bitstream/byte_writer.h"

namespace ltmc::format {

void write_significance_split(ByteWriter& w, const std::vector<int32_t>& residuals);
// Reads exactly values.size() residuals: a mask of that many bits (its padding bits clear), then
// as many nonzero residuals as it has set bits, each within the signed 32-bit range. Errors start
// with "<chunk>: " and name `what`.
bool read_significance_split(ByteReader& r, const char* chunk, const char* what, std::vector<int32_t>& values,
                             std::string& error);

}  // namespace ltmc::format
