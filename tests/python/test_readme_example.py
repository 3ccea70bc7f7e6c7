"""The README's "Use from Python" example, run as written (the text between the markers)."""
import os
import re

from conftest import SOURCE


def test_readme_python_example_runs():
    readme = (SOURCE / "README.md").read_text()
    match = re.search(r"<!-- python-example -->\s*```python\n(.*?)```", readme, re.S)
    assert match, "README.md has no python-example block"
    cwd = os.getcwd()
    try:
        os.chdir(SOURCE)  # the example opens arms/... relative to the repository
        exec(compile(match.group(1), "README.md", "exec"), {})
    finally:
        os.chdir(cwd)
