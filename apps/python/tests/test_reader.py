"""ltmc.open and its Reader against ltmc-dec --stream: same floats bit for bit, same errors."""
import gc
import glob
import os
import tracemalloc

import numpy as np
import pytest

import ltmc


def stream_frames(tools, path, vertex_count, check=True):
    """ltmc-dec --stream's frames of a file as an (F, V, 3) float32 array."""
    out = tools.stream(path, check=check).stdout
    return np.frombuffer(out, dtype="<f4").reshape(-1, vertex_count, 3)


def vector_paths():
    folder = os.environ.get("LTMC_VECTORS", "")
    return sorted(glob.glob(os.path.join(folder, "*.ltmc")))


@pytest.mark.parametrize("path", vector_paths(), ids=os.path.basename)
def test_vector_decodes_bit_for_bit_as_ltmc_dec_stream(tools, path):
    with ltmc.open(path) as reader:
        frames = np.stack(list(reader))
        assert reader.read_all().tobytes() == frames.tobytes()
    expected = tools.stream(path).stdout
    assert frames.dtype == np.float32 and frames.shape == (reader.frame_count, reader.vertex_count, 3)
    assert frames.tobytes() == expected


def test_there_are_conformance_vectors():
    assert len(vector_paths()) >= 5


def test_sample_decodes_bit_for_bit_as_ltmc_dec_stream(tools, files):
    with ltmc.open(files["default"]) as reader:
        assert (reader.vertex_count, reader.frame_count, reader.fps) == (2904, 40, 30)
        frames = reader.read_all()
    assert frames.shape == (40, 2904, 3)
    assert frames.tobytes() == tools.stream(files["default"]).stdout


def test_info_holds_the_files_header(files):
    with ltmc.open(files["gop10"]) as reader:
        info = reader.info
    assert info["vertex_count"] == 2904 and info["frame_count"] == 40 and info["gop_length"] == 10
    assert (info["version_major"], info["version_minor"]) == (1, 8)
    assert info["face_order"] == "key_frame" and info["face_count"] == reader.faces.shape[0]


def test_faces_are_the_inputs_triangles(files, sample):
    with ltmc.open(files["input_order"]) as reader:
        assert reader.info["face_order"] == "input"
        assert reader.faces.dtype == np.uint32 and reader.faces.shape == sample["faces"].shape
        assert np.array_equal(reader.faces, sample["faces"])
    with ltmc.open(files["default"]) as reader:  # the key frame's order: the same triangles, rotated
        def canonical(faces):
            rolled = np.array([np.roll(f, -int(np.argmin(f))) for f in faces])
            return rolled[np.lexsort(rolled.T[::-1])]
        assert np.array_equal(canonical(reader.faces), canonical(sample["faces"]))
        assert not reader.faces.flags.writeable


def test_decoded_frames_are_near_the_input(files, sample):
    with ltmc.open(files["default"]) as reader:
        frames = reader.read_all()
    diagonal = np.linalg.norm(sample["frames"][0].max(0) - sample["frames"][0].min(0))
    assert np.abs(frames - sample["frames"]).max() < 0.02 * diagonal


def test_iteration_gives_new_float32_arrays_from_the_current_position(files):
    with ltmc.open(files["gop10"]) as reader:
        first = next(iter(reader))
        second = reader.next_frame()
        assert first.shape == (2904, 3) and first.dtype == np.float32
        assert not np.shares_memory(first, second)
        assert reader.tell() == 2
        assert len(list(reader)) == 38
        assert reader.next_frame() is None


def test_seek_and_read_give_the_sequential_frames_in_any_order(tools, files):
    expected = stream_frames(tools, files["gop10"], 2904)
    with ltmc.open(files["gop10"]) as reader:
        for i in (37, 0, 15, 9, 10, 39, 3, 3):
            assert reader.read(i).tobytes() == expected[i].tobytes()
            assert reader.tell() == i + 1
        assert reader.read(-1).tobytes() == expected[39].tobytes()
        reader.seek(20)
        assert np.stack(list(reader)).tobytes() == expected[20:].tobytes()
        out = np.zeros((2904, 3), np.float32)
        assert reader.read(5, out=out) is out and out.tobytes() == expected[5].tobytes()


def test_frames_starts_from_the_first_frame_whatever_the_position(tools, files):
    expected = stream_frames(tools, files["gop10"], 2904)
    with ltmc.open(files["gop10"]) as reader:
        reader.read(25)
        assert len(list(reader)) == 14  # iterating goes on from the position
        assert np.stack(list(reader.frames())).tobytes() == expected.tobytes()
        assert np.stack(list(reader.frames(33))).tobytes() == expected[33:].tobytes()
        assert np.stack(list(reader.frames(-2))).tobytes() == expected[38:].tobytes()
        with pytest.raises(IndexError):
            reader.frames(40)


def test_read_out_of_range_raises_index_error(files):
    with ltmc.open(files["gop10"]) as reader:
        for bad in (40, -41, 1000):
            with pytest.raises(IndexError):
                reader.read(bad)
        assert reader.read(0).shape == (2904, 3)  # still usable


def test_next_frame_refuses_an_out_array_that_does_not_fit(files):
    with ltmc.open(files["gop10"]) as reader:
        for out in (np.zeros((2903, 3), np.float32), np.zeros((2904, 3), np.float64),
                    np.zeros((3, 2904), np.float32).T):
            with pytest.raises(ValueError):
                reader.next_frame(out)
        assert reader.tell() == 0


def test_open_memory_gives_what_open_file_gives(files):
    with open(files["gop10"], "rb") as f:
        data = f.read()
    with ltmc.open(data) as from_memory, ltmc.open(files["gop10"]) as from_file:
        assert from_memory.read_all().tobytes() == from_file.read_all().tobytes()
        assert np.array_equal(from_memory.faces, from_file.faces)


def damaged_copy(path, out, offset):
    data = bytearray(open(path, "rb").read())
    data[offset] ^= 0xFF
    with open(out, "wb") as f:
        f.write(data)
    return out


def test_flipped_byte_raises_error_after_the_frames_before_the_damage(tools, files, tmp_path):
    size = os.path.getsize(files["gop10"])
    path = damaged_copy(files["gop10"], str(tmp_path / "damaged.ltmc"), int(size * 0.6))
    decoded = stream_frames(tools, path, 2904, check=False)  # ltmc-dec's frames before it fails
    assert tools.stream(path, check=False).returncode != 0
    assert 0 < len(decoded) < 40
    frames = []
    with ltmc.open(path) as reader:
        with pytest.raises(ltmc.Error) as failure:
            for frame in reader:
                frames.append(frame)
    assert failure.value.status == ltmc.ERROR_DAMAGED
    assert failure.value.message and str(failure.value) == failure.value.message
    assert len(frames) == len(decoded)
    assert np.stack(frames).tobytes() == decoded.tobytes()
    assert np.stack(frames).tobytes() == stream_frames(tools, files["gop10"], 2904)[:len(frames)].tobytes()


def test_every_damaged_byte_gives_frames_or_an_error_never_a_crash(files, tmp_path):
    size = os.path.getsize(files["gop10"])
    for offset in range(0, size, max(1, size // 97)):
        path = damaged_copy(files["gop10"], str(tmp_path / "d.ltmc"), offset)
        try:
            with ltmc.open(path) as reader:
                for frame in reader:
                    assert frame.shape == (2904, 3)
        except ltmc.Error as e:
            assert e.status < 0 and e.message


def test_truncated_file_raises_error_after_the_frames_it_holds(tools, files, tmp_path):
    data = open(files["gop10"], "rb").read()
    path = str(tmp_path / "truncated.ltmc")
    for keep in (len(data) // 2, len(data) - 1, 20, 0):
        with open(path, "wb") as f:
            f.write(data[:keep])
        decoded = stream_frames(tools, path, 2904, check=False)
        frames = []
        with pytest.raises(ltmc.Error) as failure:
            with ltmc.open(path) as reader:
                for frame in reader:
                    frames.append(frame)
        assert failure.value.status in (ltmc.ERROR_TRUNCATED, ltmc.ERROR_NOT_LTMC, ltmc.ERROR_MALFORMED)
        assert len(frames) == len(decoded)


def test_missing_file_raises_error_io(tmp_path):
    with pytest.raises(ltmc.Error) as failure:
        ltmc.open(str(tmp_path / "missing.ltmc"))
    assert failure.value.status == ltmc.ERROR_IO


def test_a_file_that_is_not_ltmc_raises_error_not_ltmc(sample):
    with pytest.raises(ltmc.Error) as failure:
        ltmc.open(sample["rest"])
    assert failure.value.status == ltmc.ERROR_NOT_LTMC


def test_limits_refuse_larger_files_and_unknown_limits_raise_type_error(files):
    with pytest.raises(ltmc.Error) as failure:
        ltmc.open(files["gop10"], max_vertices=1000)
    assert failure.value.status == ltmc.ERROR_LIMIT
    with ltmc.open(files["gop10"], max_vertices=2904, max_frames=40) as reader:
        assert reader.frame_count == 40
    with pytest.raises(TypeError, match="max_vertexes"):
        ltmc.open(files["gop10"], max_vertexes=10)


def test_a_second_decoder_thread_gives_the_same_frames(files):
    # threads=2 prepares each next GOP while the current one plays (ltmc_settings.threads).
    with ltmc.open(files["gop10"]) as serial, ltmc.open(files["gop10"], threads=2) as threaded:
        expected = serial.read_all()
        assert np.array_equal(threaded.read_all(), expected)
        assert np.array_equal(threaded.read(25), expected[25])
        assert np.array_equal(threaded.read(3), expected[3])
    with pytest.raises(ValueError, match="threads"):
        ltmc.open(files["gop10"], threads=-1)


def test_closed_reader_raises_value_error(files):
    with ltmc.open(files["gop10"]) as reader:
        pass
    assert reader.closed
    with pytest.raises(ValueError):
        reader.next_frame()
    reader.close()  # again: nothing


def current_rss_bytes():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def test_reading_200_frames_holds_at_most_a_few_frames(files):
    frame_bytes = 2904 * 3 * 4
    with ltmc.open(files["long"]) as reader:
        assert reader.frame_count == 200
        # Python's allocations, NumPy's arrays included: the frame held and the one being decoded.
        # With the garbage collector off, a reference cycle per frame would hold every frame.
        gc.disable()
        tracemalloc.start()
        checksum, count = 0.0, 0
        rss_after_20 = None
        for frame in reader:
            checksum += float(frame[count % 2904, 0])
            count += 1
            if count == 20:
                rss_after_20 = current_rss_bytes()
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
        gc.enable()
        rss_after_200 = current_rss_bytes()
    assert count == 200 and np.isfinite(checksum)
    assert peak < 3 * frame_bytes, "iterating held %d bytes, %.1f frames" % (peak, peak / frame_bytes)
    # The whole process, the C decoder included: 180 more frames are 6 MB; allow 2 MB of noise.
    assert rss_after_200 - rss_after_20 < 2 << 20


def test_200_frame_file_reads_whole_as_its_pieces(tools, files):
    with ltmc.open(files["long"]) as reader:
        frames = reader.read_all()
    assert frames.shape == (200, 2904, 3)
    piece = stream_frames(tools, files["gop10"], 2904)
    assert all(frames[40 * i:40 * (i + 1)].tobytes() == piece.tobytes() for i in range(5))


def test_texture_coordinates_are_the_vectors_reference_ones(vectors_dir):
    """The 1.5 vector's uvs per corner are its reference u v (tests/vectors/reference), bit for bit;
    a file without texture coordinates has none."""
    import subprocess
    name = "pcow-5frames-gop3-k8-uv-seam-v1.5"
    with ltmc.open(os.path.join(vectors_dir, name + ".ltmc")) as reader:
        assert reader.info["uv_count"] == reader.uvs.shape[0] > 2904  # seam vertices have two
        assert reader.uv_indices.shape == reader.faces.shape
        per_corner = reader.uvs[reader.uv_indices.reshape(-1)]
    packed = os.path.join(vectors_dir, "reference", name + ".uv.raw.zst")
    raw = subprocess.run(["zstd", "-dc", packed], check=True, capture_output=True).stdout
    assert per_corner.astype("<f4").tobytes() == raw
    with ltmc.open(os.path.join(vectors_dir, "pcow-5frames-gop3-k8-mapdeltas-v1.4.ltmc")) as reader:
        assert reader.uvs is None and reader.uv_indices is None and reader.info["uv_count"] == 0
