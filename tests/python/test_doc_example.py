"""The example of docs/python.md runs as written and draws its figure."""

import os
import pathlib
import re


def example_code():
    doc = pathlib.Path(os.environ["SLIMO_SOURCE_DIR"], "docs", "python.md").read_text()
    section = doc.split("## Example", 1)[1]
    return re.search(r"```python\n(.*?)```", section, re.S).group(1)


def test_doc_example_runs_and_writes_the_png(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    exec(compile(example_code(), "docs/python.md", "exec"), {})
    png = tmp_path / "theta_i.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "settled" in capsys.readouterr().out
