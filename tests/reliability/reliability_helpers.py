"""Helpers of the reliability tests: drive ``granwall`` in-process and read what it said."""
import os

from granwall.cli import main

#: a run of ~0.1 s after compilation (settle 2, measure 4 wall collisions per particle)
TINY = ["--set", "run.settle=2", "--set", "run.measure=4", "--set", "run.batches=10",
        "--set", "measure.sample_interval=0.2"]


def call(argv, capsys):
    """(exit status, stdout, stderr) of ``granwall argv`` run in this process; argparse's
    SystemExit is an exit status like any other."""
    try:
        rc = main([str(a) for a in argv])
    except SystemExit as exc:
        rc = exc.code
    out, err = capsys.readouterr()
    return rc, out, err


def snapshot(folder):
    """Every file under ``folder`` with its size and modification time."""
    out = {}
    for root, _, files in os.walk(folder):
        for f in files:
            p = os.path.join(root, f)
            st = os.stat(p)
            out[p] = (st.st_size, st.st_mtime_ns)
    return out


def assert_user_error(rc, err, *words):
    """Exit status 2, one line ``granwall: error: ...`` naming ``words``, no traceback."""
    lines = err.strip().splitlines()
    assert rc == 2, err
    assert len(lines) == 1 and lines[0].startswith("granwall: error: "), err
    assert "Traceback" not in err
    for w in words:
        assert w in lines[0], (w, lines[0])
