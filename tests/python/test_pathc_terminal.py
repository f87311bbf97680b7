"""pathc -i on a terminal (a pseudo-terminal): Ctrl-C drops the line being typed and the session
goes on; Ctrl-D ends it and writes -o. (It ended the session with 130 and lost the path.)"""
import os
import select
import time

import pytest

PATHC = os.environ.get("QPATH_PATHC")


def read_for(fd, seconds):
    out, end = b"", time.monotonic() + seconds
    while time.monotonic() < end:
        ready, _, _ = select.select([fd], [], [], 0.05)
        if ready:
            try:
                out += os.read(fd, 4096)
            except OSError:
                break
    return out.decode(errors="replace")


@pytest.mark.skipif(not PATHC, reason="QPATH_PATHC names the pathc to run (ctest sets it)")
def test_ctrl_c_drops_the_line_and_the_session_goes_on(tmp_path):
    import pty
    out = tmp_path / "session.csv"
    pid, fd = pty.fork()
    if pid == 0:
        os.execv(PATHC, ["pathc", "-i", "-o", str(out)])
    assert "pathc> " in read_for(fd, 2.0)
    os.write(fd, b"straight 10\n")
    assert "length 10.000 m" in read_for(fd, 2.0)
    os.write(fd, b"turn 90 half-typed")
    read_for(fd, 0.3)
    os.write(fd, b"\x03")  # the terminal's interrupt character: SIGINT
    assert "pathc> " in read_for(fd, 1.0)
    os.write(fd, b"straight 5\n")
    assert "length 15.000 m" in read_for(fd, 2.0)  # the half-typed turn was dropped
    os.write(fd, b"\x04")  # Ctrl-D: the end
    read_for(fd, 1.0)
    _, status = os.waitpid(pid, 0)
    assert os.waitstatus_to_exitcode(status) == 0
    assert len(out.read_text().splitlines()) == 1502  # header and 15 m at 1 cm
