"""The Python package's tests compare it with the slimo executable of the same build."""

import os
import subprocess

import pytest


@pytest.fixture
def cli():
    """Runs build/bin/slimo with these arguments: (exit status, stdout, stderr)."""
    def run(*args):
        done = subprocess.run([os.environ["SLIMO_BINARY"], *args], capture_output=True,
                              text=True, check=False)
        return done.returncode, done.stdout, done.stderr
    return run


def cli_error(stderr):
    """The message of the CLI's text failure line "slimo COMMAND: error: MESSAGE"."""
    line = stderr.strip().splitlines()[-1]
    return line.split(": error: ", 1)[1]


def expect_refused_as_cli(cli, call, command_line, **keywords):
    """call(**keywords) raises ValueError with the message the CLI gives command_line (a list
    of arguments it refuses with exit status 2)."""
    status, _, err = cli(*command_line)
    assert status == 2, err
    with pytest.raises(ValueError) as refused:
        call(**keywords)
    assert str(refused.value) == cli_error(err)
