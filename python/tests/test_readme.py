"""The Python examples of README.md run as written (from the repository root) and state what
they print: every ```python block of the section "Using the library from Python" is executed,
and its `# -> value` comments are checked."""

import pathlib
import re

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def python_blocks():
    text = (ROOT / "README.md").read_text()
    section = text.split("## Using the library from Python", 1)[1].split("\n## ", 1)[0]
    return re.findall(r"```python\n(.*?)```", section, flags=re.S)


def test_the_readme_has_python_examples():
    assert len(python_blocks()) >= 2


@pytest.mark.parametrize("index", range(len(python_blocks())))
def test_readme_python_example(index, monkeypatch, tmp_path):
    monkeypatch.chdir(ROOT)
    code = python_blocks()[index].replace("/tmp/", f"{tmp_path}/")
    namespace = {}
    lines = code.splitlines()
    for number, line in enumerate(lines):
        # "expression  # -> expected": the expression must evaluate to the expected value.
        match = re.match(r"^(\S.*?)\s+# -> (.*)$", line)
        if match:
            exec("\n".join(lines[:number]), namespace)
            assert repr(eval(match.group(1), namespace)) == match.group(2), line
    exec(code, namespace)
