#pragma once
// CRC-32C (Castagnoli, reflected polynomial 0x82F63B78), as used by iSCSI and ext4.
// Every chunk of an .ltmc file carries one, so damage is found and named per chunk.
#include <cstddef>
#include <cstdint>

namespace ltmc {

// Continues a CRC over `size` more bytes. Start with crc = 0; the result of one call can be passed
// to the next to checksum data that arrives in pieces.
uint32_t crc32c(uint32_t crc, const void* data, size_t size);

}  // namespace ltmc
