"""A file whose topology changes (format 1.8 segments) through ltmc.open: each frame with its own
segment's mesh, as ltmc-dec writes them, and ltmc-info's list of segments."""
import json
import os

import numpy as np
import pytest

import ltmc


def info_segments(tools, path):
    """ltmc-info --json's segments: (first_frame, frames, vertices, faces) each."""
    listed = json.loads(tools.run("ltmc-info", path, "--json").stdout)["segments"]
    return [(s["first_frame"], s["frames"], s["vertices"], s["faces"]) for s in listed]


def stream_segments(tools, path, vertex_counts):
    """ltmc-dec --stream --segments's frames: one (V, 3) float32 array per frame, V its own."""
    raw = np.frombuffer(tools.run("ltmc-dec", path, "--stream", "--segments").stdout, dtype="<f4")
    frames, at = [], 0
    for v in vertex_counts:
        frames.append(raw[at:at + 3 * v].reshape(v, 3))
        at += 3 * v
    assert at == raw.size
    return frames


def obj_mesh(path):
    """An OBJ frame's triangles ((M, 3), 0-based) and its u v per corner ((M, 3, 2) float32, or
    None), as ltmc-dec writes them (f v or f v/vt)."""
    uv_table, faces, corner_uvs = [], [], []
    with open(path) as f:
        for line in f:
            if line.startswith("vt "):
                uv_table.append([np.float32(x) for x in line.split()[1:3]])
            elif line.startswith("f "):
                corners = [token.split("/") for token in line.split()[1:]]
                faces.append([int(c[0]) - 1 for c in corners])
                if len(corners[0]) > 1:
                    corner_uvs.append([uv_table[int(c[1]) - 1] for c in corners])
    return np.array(faces), (np.array(corner_uvs, dtype=np.float32) if corner_uvs else None)


@pytest.fixture(scope="module")
def expected(tools, segmented):
    """Per frame: the segment, the frame (ltmc-dec --stream --segments) and the OBJ's mesh."""
    segments = info_segments(tools, segmented["path"])
    per_frame = [s for s, (first, frames, _, _) in enumerate(segments) for _ in range(frames)]
    frames = stream_segments(tools, segmented["path"], [segments[s][2] for s in per_frame])
    meshes = [obj_mesh(os.path.join(segmented["obj"], "frame_%04d.obj" % t)) for t in range(len(per_frame))]
    return {"segments": segments, "segment_of": per_frame, "frames": frames, "meshes": meshes}


def check_mesh_of_frame(reader, expected, t):
    faces, corner_uvs = expected["meshes"][t]
    assert reader.segment == expected["segment_of"][t]
    assert reader.vertex_count == expected["segments"][reader.segment][2]
    assert reader.face_count == len(reader.faces) == len(faces)
    assert np.array_equal(reader.faces, faces)
    assert reader.info["segment"] == reader.segment and reader.info["vertex_count"] == reader.vertex_count
    if corner_uvs is None:
        assert reader.uvs is None and reader.uv_indices is None and reader.info["uv_count"] == 0
    else:
        assert reader.uv_indices.shape == reader.faces.shape
        assert np.array_equal(reader.uvs[reader.uv_indices], corner_uvs)


def test_segments_are_ltmc_infos(tools, segmented, expected):
    with ltmc.open(segmented["path"]) as reader:
        assert [tuple(s) for s in reader.segments] == expected["segments"]
        assert reader.segments[2] == ltmc.Segment(first_frame=7, frame_count=2, vertex_count=2905, face_count=5805)
        assert reader.info["segmented"] == 1 and reader.info["segment_count"] == 3
        assert len(reader) == 9
        assert "3 segments" in repr(reader)
    assert [s[0] for s in expected["segments"]] == [0, 4, 7]


@pytest.mark.parametrize("source", ["path", "bytes"])
def test_each_frame_comes_with_its_segments_mesh_as_ltmc_dec_writes_them(segmented, expected, source):
    with open(segmented["path"], "rb") as f:
        data = f.read()
    with ltmc.open(segmented["path"] if source == "path" else data) as reader:
        check_mesh_of_frame(reader, expected, 0)  # before the first frame: frame 0's
        count = 0
        for t, frame in enumerate(reader):
            assert frame.dtype == np.float32 and frame.shape == expected["frames"][t].shape
            assert frame.tobytes() == expected["frames"][t].tobytes()
            check_mesh_of_frame(reader, expected, t)
            count += 1
        assert count == 9


def test_seek_and_read_take_the_frames_segment(segmented, expected):
    with ltmc.open(segmented["path"], threads=2) as reader:
        for t in (8, 0, 5, 3, 4, 7, 6, 1, 8, 2):
            reader.seek(t)
            check_mesh_of_frame(reader, expected, t)  # the frame to come's, from the seek on
            assert reader.next_frame().tobytes() == expected["frames"][t].tobytes()
            check_mesh_of_frame(reader, expected, t)
        assert reader.read(-1).tobytes() == expected["frames"][8].tobytes()
        frames = list(reader.frames(3))
        assert [f.tobytes() for f in frames] == [f.tobytes() for f in expected["frames"][3:]]
        check_mesh_of_frame(reader, expected, 8)


def test_read_all_refuses_several_segments_and_read_segment_reads_each(segmented, expected):
    with ltmc.open(segmented["path"]) as reader:
        with pytest.raises(ValueError, match="changes at frame 4"):
            reader.read_all()
        for i, (first, frames, vertices, _) in enumerate(expected["segments"]):
            block = reader.read_segment(i)
            assert block.shape == (frames, vertices, 3)
            assert block.tobytes() == b"".join(f.tobytes() for f in expected["frames"][first:first + frames])
            check_mesh_of_frame(reader, expected, first)
            assert reader.tell() == first + frames
        assert reader.read_segment(-3).shape == (4, 2904, 3)
        with pytest.raises(IndexError):
            reader.read_segment(3)


def test_an_out_array_of_the_old_size_is_refused_at_a_new_topology_and_the_frame_waits(segmented, expected):
    with ltmc.open(segmented["path"]) as reader:
        reader.seek(6)
        out = np.empty((2904, 3), np.float32)
        assert reader.next_frame(out) is out and out.tobytes() == expected["frames"][6].tobytes()
        with pytest.raises(ValueError, match="2905 x 3"):
            reader.next_frame(out)
        assert reader.tell() == 7 and reader.vertex_count == 2905
        check_mesh_of_frame(reader, expected, 7)
        grown = np.empty((2905, 3), np.float32)
        assert reader.next_frame(grown) is grown and grown.tobytes() == expected["frames"][7].tobytes()


def test_a_reader_of_one_topology_is_refused_the_file_at_open_naming_the_frame(segmented, files):
    with pytest.raises(ltmc.Error) as failure:
        ltmc.open(segmented["path"], accept_topology_changes=False)
    assert failure.value.status == ltmc.ERROR_TOPOLOGY_CHANGES
    assert "topology changes at frame 4" in failure.value.message
    with ltmc.open(files["gop10"], accept_topology_changes=False) as reader:
        assert reader.read_all().shape == (40, 2904, 3)


def test_a_file_of_one_topology_is_one_segment(files):
    with ltmc.open(files["gop10"]) as reader:
        assert reader.segments == [ltmc.Segment(0, 40, 2904, reader.face_count)]
        assert reader.segment == 0 and reader.info["segmented"] == 0 and reader.info["segment_count"] == 1
        frames = reader.read_all()
        assert np.array_equal(reader.read_segment(0), frames)
