"""Running ``shock ARGV`` in the test process, for the tests of the command line."""
import shock_cli


def shock(argv, capsys):
    """(exit status, stdout, stderr) of ``shock ARGV`` run in this process."""
    try:
        rc = shock_cli.main([str(a) for a in argv])
    except SystemExit as exc:             # argparse
        rc = exc.code
    out, err = capsys.readouterr()
    return rc, out, err


def one_line(err):
    """The one non-blank line of `err` (asserting there is one, and no traceback)."""
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]
