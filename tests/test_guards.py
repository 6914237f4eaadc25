"""Issue 30: the guards, one per class - file readers (truncated, damaged, wrong shape or
type, curve dialects), outputs that would land on inputs, sizes checked against the
machine before any work, signals, and the kernel folder's owner and mode. The
generated inputs that drive the same guards are in tests/test_fuzz.py."""
import json
import os
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import shock_cli
import sim
from shockbase.curves import load_curves
from shockbase.errors import InputError
from shockbase.readers import read_json, read_npz, read_text
from shock_cmd import one_line, shock

TINY = ('name = "tiny"\nbox = 30.0\nt_end = 20.0\nn_samples = 4\nseeds = [1]\n'
        'observables = ["radius", "moving"]\n')


@pytest.fixture(scope="module")
def run_file(tmp_path_factory):
    """A tiny finished run: RUN.npz + RUN.json (an ensemble of one seed)."""
    d = tmp_path_factory.mktemp("run")
    (d / "tiny.toml").write_text(TINY)
    assert shock_cli.main(["simulate", str(d / "tiny.toml"), "-o", str(d / "RUN"), "-q"]) == 0
    return d / "RUN.npz"


def snapshot_files(folder):
    return {p: p.read_bytes() for p in Path(folder).rglob("*") if p.is_file()}


# ---- 1. one guarded reader per kind -------------------------------------------------
def test_a_truncated_or_damaged_npz_is_one_line(run_file, tmp_path, capsys):
    data = run_file.read_bytes()
    for name, blob in [("cut.npz", data[: len(data) // 2]), ("head.npz", data[:40]),
                       ("flip.npz", data[:200] + bytes(b ^ 0xFF for b in data[200:260])
                        + data[260:])]:
        p = tmp_path / name
        p.write_bytes(blob)
        rc, _, err = shock(["export", p, "-o", tmp_path / f"{name}.csv"], capsys)
        assert rc == 2 and str(p) in one_line(err), err
        assert not (tmp_path / f"{name}.csv").exists()
        with pytest.raises(InputError, match="damaged or truncated|not a granular"):
            read_npz(p)


def test_a_corrupt_checkpoint_on_resume_is_one_line(tmp_path, capsys):
    (tmp_path / "tiny.toml").write_text(TINY)
    ck = tmp_path / "ck.npz"
    assert shock(["simulate", tmp_path / "tiny.toml", "-o", tmp_path / "a", "-q",
                  "--checkpoint", ck], capsys)[0] == 0
    data = ck.read_bytes()
    ck.write_bytes(data[: len(data) - 300])
    rc, _, err = shock(["simulate", tmp_path / "tiny.toml", "-o", tmp_path / "b", "-q",
                        "--checkpoint", ck, "--resume"], capsys)
    assert rc == 2 and "ck.npz" in one_line(err) and "truncated" in err
    assert ck.read_bytes() == data[: len(data) - 300]


def test_metadata_of_the_wrong_shape_is_one_line(run_file, tmp_path, capsys):
    arrays, meta = read_npz(run_file)
    for bad_meta in ([1, 2], {"kind": "ensemble", "scene": [1]}, "text"):
        p = tmp_path / "bad.npz"
        np.savez(p, **arrays, meta_json=np.array(json.dumps(bad_meta)))
        rc, _, err = shock(["export", p, "-o", tmp_path / "bad_R.csv"], capsys)
        assert rc == 2 and str(p) in one_line(err)
    # the right metadata with a series of the wrong length
    p = tmp_path / "short.npz"
    short = dict(arrays, radius_mean=arrays["radius_mean"][:2])
    np.savez(p, **short, meta_json=np.array(json.dumps(meta)))
    rc, _, err = shock(["export", p, "-o", tmp_path / "short_R.csv"], capsys)
    assert rc == 2 and "radius_mean" in one_line(err) and "short.npz" in err


def test_a_json_sidecar_that_is_a_list_is_one_line(tmp_path, capsys):
    (tmp_path / "c.csv").write_text("t,R\n1,2\n2,3\n3,4\n")
    (tmp_path / "c.json").write_text("[1, 2, 3]")
    rc, _, err = shock(["fit", tmp_path / "c.csv", "-o", tmp_path / "fit"], capsys)
    assert rc == 2 and "c.json" in one_line(err) and "holds a list" in err
    with pytest.raises(InputError, match="holds an object .* this one holds a list"):
        read_json(tmp_path / "c.json", "sidecar", kind=dict)


CURVE_DIALECTS = {
    "bom": "\ufefft,R\n1,2.5\n2,3.5\n4,4.25\n",
    "tabs": "t\tR\n1\t2.5\n2\t3.5\n4\t4.25\n",
    "semicolons, decimal commas": "t;R\n1;2,5\n2;3,5\n4;4,25\n",
    "tabs, decimal commas": "t\tR\n1\t2,5\n2\t3,5\n4\t4,25\n",
    "spaces, decimal commas, no header": "1  2,5\n2  3,5\n4  4,25\n",
    "no header": "1,2.5\n2,3.5\n4,4.25\n",
    "crlf, comment, bom": "\ufeff# digitized\r\nt,R\r\n1,2.5\r\n2,3.5\r\n4,4.25\r\n",
}


@pytest.mark.parametrize("dialect", sorted(CURVE_DIALECTS))
def test_curve_dialects_parse_to_the_same_numbers(tmp_path, dialect):
    p = tmp_path / "c.csv"
    p.write_text(CURVE_DIALECTS[dialect], newline="")
    (c,) = load_curves(p)
    assert np.array_equal(c.t, [1, 2, 4]) and np.array_equal(c.R, [2.5, 3.5, 4.25])


def test_utf16_and_binary_curve_files(tmp_path):
    p = tmp_path / "u16.csv"
    p.write_bytes("t\tR\n1\t2\n2\t3\n".encode("utf-16"))
    (c,) = load_curves(p)
    assert np.array_equal(c.R, [2, 3])
    p.write_bytes(b"t,R\n1,2\n\x00\x01\x02")
    with pytest.raises(InputError, match="binary content"):
        load_curves(p)
    p.write_bytes(b"t,R\n1,\xe9\n")
    with pytest.raises(InputError, match="byte 6 is not UTF-8"):
        read_text(p, "data")
    p.write_text("t;R\n1;abc\n")
    with pytest.raises(InputError, match="'abc' is not a number.*semicolon"):
        load_curves(p)


def test_export_never_writes_over_the_runs_own_json(run_file, capsys):
    side = run_file.with_suffix(".json")
    before = side.read_bytes()
    out = run_file.with_suffix(".csv")
    for extra in ([], ["--force"]):
        rc, _, err = shock(["export", run_file, "-o", out] + extra, capsys)
        assert rc == 2 and "result's own file" in one_line(err), err
        assert side.read_bytes() == before and not out.exists()


def test_a_fit_never_writes_over_its_data(tmp_path, capsys):
    p = tmp_path / "curve.csv"
    p.write_text("t,R\n" + "".join(f"{t},{t ** (1 / 3):.6g}\n" for t in range(1, 30)))
    before = p.read_bytes()
    rc, _, err = shock(["fit", p, "-o", tmp_path, "--force", "--no-figure"], capsys)
    assert rc == 2 and "which is the input" in one_line(err) and p.read_bytes() == before


# ---- 2. sizes against the machine, before any work ------------------------------------
@pytest.fixture
def no_build(monkeypatch):
    import sim.initial

    def boom(*a, **k):
        raise AssertionError("work started before the size check")
    monkeypatch.setattr(sim.initial, "initial_state", boom)
    monkeypatch.setattr(sim.runner, "sample_times", boom)


@pytest.mark.parametrize("text, words", [
    ("n_samples = 1000000000", "1,000,000,000 samples"),
    ("box = 1e6", "smaller box"),
    ("snapshot_times = [" + ", ".join(["1.0"] * 20000) + "]\nbox = 2000.0",
     "20000 snapshots"),
    ("n_samples = 2000000\nbox = 2000.0", "event limit"),
])
def test_sizes_are_refused_with_their_numbers(tmp_path, capsys, no_build, text, words):
    p = tmp_path / "s.toml"
    p.write_text(f'name = "big"\n{text}\n')
    rc, _, err = shock(["simulate", p, "-o", tmp_path / "o"], capsys)
    assert rc == 2 and words in one_line(err)
    with pytest.raises(InputError):
        sim.run_scene(sim.Scene.load(p))


def test_workers_and_sweep_points_are_counted(tmp_path, capsys):
    (tmp_path / "tiny.toml").write_text(TINY)
    rc, _, err = shock(["simulate", tmp_path / "tiny.toml", "-o", tmp_path / "o",
                        "--workers", 10 ** 6], capsys)
    assert rc == 2 and "1,000,000 local worker processes" in one_line(err)
    lists = ", ".join(str(0.01 * (i + 1)) for i in range(99))
    (tmp_path / "sw.toml").write_text(TINY + f"[sweep]\nphi = [{lists}]\n"
                                      f"restitution = [{lists}]\ndelta = [{lists}]\n"
                                      f"v0 = [{lists}]\n")
    t0 = time.perf_counter()
    rc, _, err = shock(["sweep", tmp_path / "sw.toml", "-o", tmp_path / "sw"], capsys)
    assert rc == 2 and "96,059,601 sweep points" in one_line(err)
    assert time.perf_counter() - t0 < 30       # refused before expanding 1e8 scenes
    assert not (tmp_path / "sw" / "index.json").exists()


# ---- 3. signals -------------------------------------------------------------------------
# elastic, so every particle keeps colliding to t_end: minutes of work on any machine, and
# the run is still going when the test's signal comes (an inelastic blast in this box
# can end within a second once its kernel is compiled)
SLOW = ('name = "slow"\nbox = 60.0\nt_end = 1e6\nn_samples = 400\nseeds = [1]\n'
        'restitution = 1.0\ndelta = 0.0\n')


def _start(tmp_path, *extra):
    (tmp_path / "slow.toml").write_text(SLOW)
    ck = tmp_path / "ck.npz"
    proc = subprocess.Popen([sys.executable, "-m", "shock_cli", "simulate",
                             str(tmp_path / "slow.toml"), "-o", str(tmp_path / "out"),
                             "--checkpoint", str(ck), "--checkpoint-every", "0.2", "-q",
                             *extra], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, cwd=tmp_path)
    t0 = time.perf_counter()
    while not ck.exists():                  # a checkpoint: samples are being taken
        assert proc.poll() is None and time.perf_counter() - t0 < 120, proc.stderr.read()
        time.sleep(0.1)
    return proc, ck


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGHUP])
def test_sigterm_and_sighup_keep_the_samples_like_ctrl_c(tmp_path, sig):
    proc, ck = _start(tmp_path)
    time.sleep(0.5)
    assert proc.poll() is None, "the run ended before the signal"
    proc.send_signal(sig)
    out, err = proc.communicate(timeout=120)
    assert proc.returncode == 128 + sig, err
    arrays, meta = read_npz(tmp_path / "out.partial.npz")
    assert meta["status"] == "interrupted" and len(arrays["t"]) >= 1
    ck_arrays, ck_meta = read_npz(ck, "checkpoint")
    assert ck_meta["next_sample"] == len(arrays["t"])
    assert "Traceback" not in err and "interrupted" in err


def test_a_second_signal_ends_at_once():
    # the first signal starts a long clean-up (as writing a big partial result is); the
    # second one, during it, ends the process at once with 128 + its number
    code = ("import os, signal, time\n"
            "from shockbase import signals\n"
            "with signals.stop_on_signals():\n"
            "    try:\n"
            "        os.kill(os.getpid(), signal.SIGTERM); time.sleep(30)\n"
            "    except signals.Interrupted:\n"
            "        os.kill(os.getpid(), signal.SIGHUP); time.sleep(30)\n"
            "        print('clean-up finished')\n")
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=60)
    assert proc.returncode == 128 + signal.SIGHUP and time.perf_counter() - t0 < 25
    assert "clean-up finished" not in proc.stdout and "stopping at once" in proc.stderr


def test_a_signal_while_a_result_is_written_waits_for_the_write():
    from shockbase import signals

    with signals.stop_on_signals():
        with pytest.raises(signals.Interrupted):
            with signals.deferred():
                os.kill(os.getpid(), signal.SIGTERM)
                time.sleep(0.2)
                written = True              # the block ran to its end
        assert written and signals.exit_status() == 143


def test_the_handler_turns_signals_into_interrupted():
    from shockbase import signals

    with signals.stop_on_signals():
        with pytest.raises(signals.Interrupted) as info:
            os.kill(os.getpid(), signal.SIGHUP)
            time.sleep(1)
        assert info.value.signum == signal.SIGHUP and signals.exit_status() == 129
        assert isinstance(info.value, KeyboardInterrupt)
    assert signal.getsignal(signal.SIGTERM) is signal.SIG_DFL


# ---- 6. the kernel folder ---------------------------------------------------------------
def test_kernel_folder_owned_by_another_user_or_writable_by_others(tmp_path, monkeypatch):
    from sim.core.build import kernel_dir

    theirs = tmp_path / "theirs"
    theirs.mkdir(mode=0o700)
    os.chown(theirs, 65534, 65534)                  # nobody
    monkeypatch.setenv("SHOCK_KERNEL_DIR", str(theirs))
    with pytest.raises(InputError, match="SHOCK_KERNEL_DIR=.*owned by user 65534, not by you.*set it to a folder you own"):
        kernel_dir()
    shared = tmp_path / "shared"
    shared.mkdir()
    shared.chmod(0o777)
    monkeypatch.setenv("SHOCK_KERNEL_DIR", str(shared))
    with pytest.raises(InputError, match="can be written by others"):
        kernel_dir()
    loose = tmp_path / "loose"                      # safe folder, unsafe parent
    loose.mkdir(mode=0o777)
    loose.chmod(0o777)
    (loose / "k").mkdir(mode=0o700)
    monkeypatch.setenv("SHOCK_KERNEL_DIR", str(loose / "k"))
    with pytest.raises(InputError, match="parent .*loose can be written by others"):
        kernel_dir()
    link = tmp_path / "link"
    link.symlink_to(theirs)
    monkeypatch.setenv("SHOCK_KERNEL_DIR", str(link))
    with pytest.raises(InputError, match="symbolic link"):
        kernel_dir()
    mine = tmp_path / "mine" / "kernels"
    monkeypatch.setenv("SHOCK_KERNEL_DIR", str(mine))
    assert kernel_dir() == mine
    for p in (mine, mine.parent, mine / "__pycache__"):
        assert stat.S_IMODE(p.stat().st_mode) & 0o077 == 0


def test_the_shared_temp_folder_is_never_used_as_it_is(tmp_path, monkeypatch):
    import tempfile

    from sim.core import build

    monkeypatch.delenv("SHOCK_KERNEL_DIR", raising=False)
    monkeypatch.delenv("GRANULAR_SHOCK_KERNEL_DIR", raising=False)
    home = tmp_path / "home"
    home.mkdir()
    home.chmod(0o500)                                # a read-only home (not for root:
    monkeypatch.setattr(Path, "home", lambda: home)  # root writes anyway, so the home
    (home / ".cache").mkdir()                        # cache is made unsafe instead)
    (home / ".cache").chmod(0o777)
    shared = tmp_path / "tmp"
    shared.mkdir()
    shared.chmod(0o1777)                             # like /tmp: sticky, all may write
    monkeypatch.setattr(tempfile, "gettempdir", lambda: str(shared))
    got = build.kernel_dir()
    assert got.parent == shared and got.name == f"granular-shock-kernels-{os.geteuid()}"
    assert stat.S_IMODE(got.stat().st_mode) == 0o700
    # someone else made that folder first: refused in one line, never used
    for p in sorted(got.rglob("*"), reverse=True):
        p.rmdir()
    got.rmdir()
    got.mkdir(mode=0o700)
    os.chown(got, 65534, 65534)
    with pytest.raises(InputError, match="no safe folder.*owned by user 65534.*set "
                                         "SHOCK_KERNEL_DIR"):
        build.kernel_dir()
