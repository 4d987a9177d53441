"""ltmc.encode and ltmc.Encoder against `ltmc-enc -` (live input): the same options give the same
bytes, and bad frames and arguments fail as the encoder API says."""
import os

import numpy as np
import pytest

import ltmc

pytestmark = pytest.mark.skipif(not ltmc.encoder_available(), reason="libltmc_enc is not built")


def read_bytes(path):
    with open(path, "rb") as f:
        return f.read()


@pytest.mark.parametrize("cli_options, options, target", [
    ([], {}, None),
    (["--gop", "3", "--clusters", "8"], {"gop": 3, "clusters": 8}, None),
    (["--target", "kg=1"], {}, "kg=1"),
], ids=["defaults", "gop3-clusters8", "target-kg1"])
def test_encode_writes_the_bytes_of_ltmc_enc_live(tools, sample, tmp_path, cli_options, options, target):
    expected = tools.encode_live(sample["rest"], sample["frames"], tmp_path / "cli.ltmc", *cli_options)
    stats = ltmc.encode(tmp_path / "py.ltmc", sample["frames"], sample["faces"], target=target, **options)
    assert read_bytes(tmp_path / "py.ltmc") == expected
    assert stats.bytes == len(expected) and stats.frames == 40
    assert stats.bpvf == pytest.approx(8 * len(expected) / (40 * 2904))


def test_every_option_maps_onto_ltmc_enc_s(tools, sample, tmp_path):
    frames = sample["frames"][:12]
    cases = [
        (["--modes", "0", "--anchors", "0", "--matrix-bits", "0"], {"modes": 0, "anchors": 0, "matrix_bits": 0}),
        (["--matrix-dead-zone", "0", "--mode-dead-zone", "0", "--mode-bits", "8", "--key-qp", "12"],
         {"matrix_dead_zone": 0, "mode_dead_zone": 0, "mode_bits": 8, "key_qp": 12}),
        (["--anchor-bits", "12", "--matrix-bits", "7", "--modes", "5", "--mode-min-energy", "2",
          "--matrix-dead-zone", "0.2", "--mode-dead-zone", "0.1"],
         {"anchor_bits": 12, "matrix_bits": 7, "modes": 5, "mode_min_energy": 2.0, "matrix_dead_zone": 0.2,
          "mode_dead_zone": 0.1}),
        (["--labels", "frame", "--keep-face-order", "--no-cuts", "--gop", "4", "--max-delay", "6", "--threads", "1"],
         {"labels": "frame", "keep_face_order": True, "no_cuts": True, "gop": 4, "max_delay": 6, "threads": 1}),
        (["--mode", "paper"], {"mode": "paper"}),
        (["--mode", "paper", "--clusters", "16", "--modes", "4"], {"mode": "paper", "clusters": 16, "modes": 4}),
    ]
    for cli_options, options in cases:
        expected = tools.encode_live(sample["rest"], frames, tmp_path / "cli.ltmc", *cli_options)
        ltmc.encode(tmp_path / "py.ltmc", frames, sample["faces"], **options)
        assert read_bytes(tmp_path / "py.ltmc") == expected, options


def test_fps_is_recorded_in_the_file(sample, tmp_path):
    ltmc.encode(tmp_path / "a.ltmc", sample["frames"][:6], sample["faces"], fps=24, gop=3)
    with ltmc.open(tmp_path / "a.ltmc") as reader:
        assert reader.fps == 24


def test_an_iterable_of_frames_gives_the_arrays_bytes(sample, tmp_path):
    frames = sample["frames"][:12]
    ltmc.encode(tmp_path / "array.ltmc", frames, sample["faces"], gop=6)
    ltmc.encode(tmp_path / "generator.ltmc", (f.astype(np.float64) for f in frames), sample["faces"].tolist(), gop=6)
    assert read_bytes(tmp_path / "array.ltmc") == read_bytes(tmp_path / "generator.ltmc")


def test_encoder_push_and_close_give_encodes_bytes_and_stats(sample, tmp_path):
    frames = sample["frames"][:12]
    ltmc.encode(tmp_path / "whole.ltmc", frames, sample["faces"], gop=6)
    with ltmc.Encoder(tmp_path / "pushed.ltmc", sample["faces"], 2904, gop=6) as encoder:
        for frame in frames:
            encoder.push(frame)
        assert not os.path.exists(tmp_path / "pushed.ltmc")  # named once finished
    assert read_bytes(tmp_path / "pushed.ltmc") == read_bytes(tmp_path / "whole.ltmc")
    stats = encoder.stats
    assert stats.bytes == os.path.getsize(tmp_path / "pushed.ltmc") and stats.frames == 12
    assert sum(stats.parts.values()) == stats.bytes
    assert [(g["first_frame"], g["frames"]) for g in stats.gops] == [(0, 6), (6, 6)]
    assert encoder.close() is stats  # again: the same


def test_the_file_decodes_to_the_frames_within_the_target(sample, tmp_path):
    stats = ltmc.encode(tmp_path / "t.ltmc", sample["frames"], sample["faces"], target="vertex=0.5",
                        keep_face_order=True)
    with ltmc.open(tmp_path / "t.ltmc") as reader:
        assert np.array_equal(reader.faces, sample["faces"])
        decoded = reader.read_all()
    assert all(g["target_met"] for g in stats.gops) and stats.gops_missing_target == 0
    original = sample["frames"].astype(np.float64)  # the unit: the original's mean edge over all frames
    mean_edge = np.linalg.norm(original[:, sample["faces"][:, [1, 2, 0]]] - original[:, sample["faces"]], axis=3).mean()
    assert np.linalg.norm(decoded - sample["frames"], axis=2).max() <= 0.5 * mean_edge * 1.001


@pytest.mark.parametrize("frames, gop", [(1, None), (11, 10), (3, 2)], ids=["one-frame", "11-frames-gop10", "3-frames-gop2"])
def test_a_group_of_one_frame_with_a_target_gives_a_file_of_every_frame(sample, tmp_path, frames, gop):
    # Groups of one frame with a target once killed the process (SIGFPE in the mode fit).
    options = {} if gop is None else {"gop": gop}
    stats = ltmc.encode(tmp_path / "one.ltmc", sample["frames"][:frames], sample["faces"], target="kg=0.5", **options)
    assert stats.frames == frames
    with ltmc.Encoder(tmp_path / "pushed.ltmc", sample["faces"], 2904, target="kg=0.5", **options) as encoder:
        for frame in sample["frames"][:frames]:
            encoder.push(frame)
    assert read_bytes(tmp_path / "pushed.ltmc") == read_bytes(tmp_path / "one.ltmc")
    with ltmc.open(tmp_path / "one.ltmc") as reader:
        assert reader.read_all().shape == (frames, 2904, 3)


def test_nan_frame_raises_error_naming_it_and_the_file_ends_after_the_frames_before(tools, sample, tmp_path):
    frames = sample["frames"][:10].copy()
    frames[7, 100, 1] = np.nan
    with pytest.raises(ltmc.Error) as failure:
        ltmc.encode(tmp_path / "nan.ltmc", frames, sample["faces"], gop=3)
    assert failure.value.status == ltmc.ERROR_INVALID_ARGUMENT
    assert "7" in failure.value.message
    with ltmc.open(tmp_path / "nan.ltmc") as reader:
        assert reader.frame_count == 7
        decoded = reader.read_all()
    assert decoded.tobytes() == tools.stream(tmp_path / "nan.ltmc").stdout
    # The frames before are the ones a file of those 7 frames holds.
    ltmc.encode(tmp_path / "seven.ltmc", frames[:7], sample["faces"], gop=3)
    assert read_bytes(tmp_path / "nan.ltmc") == read_bytes(tmp_path / "seven.ltmc")


def test_encoder_after_a_refused_frame_takes_no_more_and_close_keeps_the_frames_before(sample, tmp_path):
    bad = sample["frames"][2].copy()
    bad[0, 0] = np.inf
    encoder = ltmc.Encoder(tmp_path / "e.ltmc", sample["faces"], 2904, gop=2)
    encoder.push(sample["frames"][0])
    encoder.push(sample["frames"][1])
    with pytest.raises(ltmc.Error):
        encoder.push(bad)
    with pytest.raises(ltmc.Error):
        encoder.push(sample["frames"][3])
    assert encoder.close().frames == 2
    with ltmc.open(tmp_path / "e.ltmc") as reader:
        assert reader.frame_count == 2


def test_an_exception_in_the_with_block_leaves_the_path_as_it_was(sample, tmp_path):
    path = tmp_path / "kept.ltmc"
    path.write_bytes(b"what was there")
    with pytest.raises(KeyError):
        with ltmc.Encoder(path, sample["faces"], 2904, gop=2) as encoder:
            for frame in sample["frames"][:5]:
                encoder.push(frame)
            raise KeyError("the producer failed")
    assert path.read_bytes() == b"what was there"
    assert [p.name for p in tmp_path.iterdir()] == ["kept.ltmc"]  # no temporary file left


def test_an_iterable_that_raises_leaves_the_path_as_it_was(sample, tmp_path):
    def frames():
        yield from sample["frames"][:4]
        raise RuntimeError("the simulation failed")
    with pytest.raises(RuntimeError):
        ltmc.encode(tmp_path / "x.ltmc", frames(), sample["faces"], gop=2)
    assert not os.path.exists(tmp_path / "x.ltmc")


def test_a_frame_of_the_wrong_shape_raises_value_error(sample, tmp_path):
    with ltmc.Encoder(tmp_path / "w.ltmc", sample["faces"], 2904, gop=2) as encoder:
        for bad in (np.zeros((2903, 3)), np.zeros((2904, 2)), np.zeros(3 * 2904)):
            with pytest.raises(ValueError):
                encoder.push(bad)
        encoder.push(sample["frames"][0])  # still takes frames
    assert encoder.stats.frames == 1
    with pytest.raises(ValueError):  # the first frame of encode's frames must be (V, 3)
        ltmc.encode(tmp_path / "f.ltmc", sample["frames"].reshape(40, -1), sample["faces"])
    with pytest.raises(ValueError):
        ltmc.encode(tmp_path / "f.ltmc", [], sample["faces"])
    # A later frame of another shape: the file ends after the frames before it.
    with pytest.raises(ValueError):
        ltmc.encode(tmp_path / "g.ltmc", [sample["frames"][0], sample["frames"][1], np.zeros((5, 3))],
                    sample["faces"], gop=2)
    with ltmc.open(tmp_path / "g.ltmc") as reader:
        assert reader.frame_count == 2


def test_bad_faces_raise_before_anything_is_written(sample, tmp_path):
    faces = sample["faces"]
    for bad, error in ((faces[:, :2], ValueError), (faces.astype(np.float64), TypeError),
                       (np.vstack([faces, [[0, 1, 2904]]]), ValueError), (np.vstack([faces, [[0, -1, 2]]]), ValueError),
                       (faces[:0], ValueError)):
        with pytest.raises(error):
            ltmc.encode(tmp_path / "b.ltmc", sample["frames"][:2], bad)
    assert not os.path.exists(tmp_path / "b.ltmc")


def test_unknown_options_raise_type_error_naming_them(sample, tmp_path):
    with pytest.raises(TypeError, match="cluster, gop_size"):
        ltmc.encode(tmp_path / "u.ltmc", sample["frames"][:2], sample["faces"], cluster=8, gop_size=3)
    with pytest.raises(TypeError, match="gop"):
        ltmc.Encoder(tmp_path / "u.ltmc", sample["faces"], 2904, gop="3")
    with pytest.raises(TypeError, match="no_cuts"):
        ltmc.Encoder(tmp_path / "u.ltmc", sample["faces"], 2904, no_cuts=1)


@pytest.mark.parametrize("target, options", [
    ("kg=0.5", {"clusters": 8}), ("kg=0.5", {"modes": 4}), ("normal=3", {"mode_bits": 9}),
    ("bpvf=2", {"mode": "paper"}), ("kg", {}), ("kg=-1", {}), ("size=3", {}), ("kg=nan", {}),
])
def test_a_bad_target_or_one_with_what_it_chooses_raises_value_error(sample, tmp_path, target, options):
    with pytest.raises(ValueError):
        ltmc.Encoder(tmp_path / "t.ltmc", sample["faces"], 2904, target=target, **options)


@pytest.mark.parametrize("options", [
    {"gop": 0}, {"clusters": 70000}, {"key_qp": 25}, {"matrix_dead_zone": 0.6}, {"modes": 65},
    {"labels": "frames"}, {"mode": "fast"}, {"anchor_step": -1.0}, {"fps": 0},
], ids=lambda o: ",".join(o))
def test_out_of_range_options_raise_value_error(sample, tmp_path, options):
    with pytest.raises(ValueError):
        ltmc.Encoder(tmp_path / "r.ltmc", sample["faces"], 2904, **options)


def test_a_file_that_cannot_be_written_raises_error(sample, tmp_path):
    with pytest.raises(ltmc.Error) as failure:
        ltmc.encode(tmp_path / "missing-folder" / "x.ltmc", sample["frames"][:2], sample["faces"])
    assert failure.value.status == ltmc.ERROR_IO and failure.value.message


def test_closing_without_frames_raises_error_and_writes_nothing(sample, tmp_path):
    encoder = ltmc.Encoder(tmp_path / "none.ltmc", sample["faces"], 2904)
    with pytest.raises(ltmc.Error) as failure:
        encoder.close()
    assert failure.value.status < 0 and failure.value.message
    assert not os.path.exists(tmp_path / "none.ltmc")
    with pytest.raises(ValueError):
        encoder.push(sample["frames"][0])


def test_uvs_are_sent_once_and_read_back_within_half_a_step(sample, tmp_path):
    faces, first = sample["faces"], sample["frames"][0]
    corners = first[faces][:, :, :2]                       # (M, 3, 2): a projection onto x y
    corners = (corners - corners.min(axis=(0, 1))) / np.ptp(corners.reshape(-1, 2), axis=0)
    corners[faces[:, 0] > 1452, :, 0] += 1.0               # a second island: a seam between them
    stats = ltmc.encode(tmp_path / "uv.ltmc", sample["frames"][:6], faces, gop=3, uvs=corners)
    assert stats.parts["uv_bytes"] > 0 and sum(stats.parts.values()) == stats.bytes
    plain = ltmc.encode(tmp_path / "plain.ltmc", sample["frames"][:6], faces, gop=3)
    assert plain.parts["uv_bytes"] == 0
    with ltmc.open(tmp_path / "uv.ltmc") as reader:
        assert reader.info["version_minor"] == 8   # every file written is 1.8
        decoded = reader.uvs[reader.uv_indices]            # (M, 3, 2) in the file's face order
        file_faces = reader.faces
    # Match the file's faces (another order, another first corner) to the input's.
    def key(face):
        r = int(np.argmin(face))
        return tuple(np.roll(face, -r)), r
    position = {}
    for j, face in enumerate(faces):
        k, r = key(face)
        position.setdefault(k, []).append((j, r))
    step = np.ptp(corners.reshape(-1, 2), axis=0) / 4095
    worst = np.zeros(2)
    for j, face in enumerate(file_faces):
        k, r = key(face)
        i, ri = position[k].pop()
        worst = np.maximum(worst, np.abs(np.roll(decoded[j], -r, axis=0) - np.roll(corners[i], -ri, axis=0)).max(axis=0))
    assert np.all(worst <= step / 2 * 1.001 + 1e-7)
    with pytest.raises(ValueError):
        ltmc.encode(tmp_path / "bad.ltmc", sample["frames"][:3], faces, uvs=corners[:-1])
