// Draco's frame reader for the web benchmarks (run.mjs's page, sequence_worker.js), as
// DRACOLoader's worker reads a frame: a decoder per buffer, positions and indices copied out of
// the heap. A classic script (a page's script tag, a worker's importScripts): it defines
// dracoFrameReader(d3), which gives the function that decodes one frame with draco3d's module d3.
function dracoFrameReader(d3) {
  return function dracoFrame(array) {
    const dd = new d3.Decoder();
    try {
      if (dd.GetEncodedGeometryType(array) !== d3.TRIANGULAR_MESH) throw new Error('not a mesh');
      const mesh = new d3.Mesh();
      const status = dd.DecodeArrayToMesh(array, array.byteLength, mesh);
      if (!status.ok() || mesh.ptr === 0) throw new Error(`draco: ${status.error_msg()}`);
      const attribute = dd.GetAttribute(mesh, dd.GetAttributeId(mesh, d3.POSITION));
      const values = mesh.num_points() * attribute.num_components(), indices = mesh.num_faces() * 3;
      let ptr = d3._malloc(values * 4);
      dd.GetAttributeDataArrayForAllPoints(mesh, attribute, d3.DT_FLOAT32, values * 4, ptr);
      const positions = new Float32Array(d3.HEAPF32.buffer, ptr, values).slice();
      d3._free(ptr);
      dd.GetTrianglesUInt32Array(mesh, indices * 4, (ptr = d3._malloc(indices * 4)));
      const index = new Uint32Array(d3.HEAPF32.buffer, ptr, indices).slice();
      d3._free(ptr);
      d3.destroy(mesh);
      return { positions, index };
    } finally {
      d3.destroy(dd);
    }
  };
}
