// CHOLMOD builds: nested dissection of the faces' graph by METIS, through cholmod_metis.
#include <cholmod.h>

#include <algorithm>

#include "codec/common/vertex_order.h"

namespace ltmc {

std::vector<uint32_t> cholmod_vertex_order(const std::vector<uint32_t>& faces, uint32_t vertex_count) {
  // The faces' graph as the pattern of a symmetric matrix (its lower triangle, the diagonal
  // included): column c holds c and every vertex r > c that shares a face with it.
  const uint32_t n = vertex_count;
  std::vector<std::vector<uint32_t>> below(n);
  for (size_t j = 0; j + 2 < faces.size(); j += 3)
    for (int r = 0; r < 3; ++r) {
      const uint32_t a = faces[j + r], b = faces[j + (r + 1) % 3];
      if (a < n && b < n && a != b) below[std::min(a, b)].push_back(std::max(a, b));
    }
  std::vector<int> column_start(size_t(n) + 1, 0), row;
  for (uint32_t c = 0; c < n; ++c) {
    std::vector<uint32_t>& rows = below[c];
    std::sort(rows.begin(), rows.end());
    rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
    row.push_back(int(c));
    for (uint32_t r : rows) row.push_back(int(r));
    column_start[c + 1] = int(row.size());
    std::vector<uint32_t>().swap(rows);
  }
  cholmod_common common;
  cholmod_start(&common);
  common.print = 0;
  common.error_handler = nullptr;
  cholmod_sparse pattern{};
  pattern.nrow = pattern.ncol = n;
  pattern.nzmax = row.size();
  pattern.p = column_start.data();
  pattern.i = row.data();
  pattern.stype = -1;
  pattern.itype = CHOLMOD_INT;
  pattern.xtype = CHOLMOD_PATTERN;
  pattern.dtype = CHOLMOD_DOUBLE;
  pattern.sorted = true;
  pattern.packed = true;
  std::vector<int> perm(n);
  const bool ok =
      n > 0 && cholmod_metis(&pattern, nullptr, 0, true, perm.data(), &common) && common.status == CHOLMOD_OK;
  cholmod_finish(&common);
  if (!ok) return {};  // then each system is ordered by CHOLMOD's own choice
  return std::vector<uint32_t>(perm.begin(), perm.end());
}

}  // namespace ltmc
