"""`use` path rules: a quoted path names a .vh file (VH118, refused before it is read),
and a relative one stays in the project (VH119) unless VHPATH holds the target."""

from __future__ import annotations

import json
import os
import subprocess
import sys

SK = "skeleton S { joint a root { at (0, 1, 0) m } }\n"


def check(path, env=None):
    run = subprocess.run(
        [sys.executable, "-m", "vhdsl", "check", "--format", "json", str(path)],
        capture_output=True, text=True, env=dict(os.environ, **(env or {})),
    )
    return run.returncode, json.loads(run.stdout), run.stdout + run.stderr


def test_a_non_vh_file_is_never_read_or_echoed(tmp_path):
    secret = tmp_path / "secret.txt"
    secret.write_text("root:x:0:0:SECRET-LINE:/root:/bin/bash\n")
    (tmp_path / "vhc.toml").write_text("")
    main = tmp_path / "main.vh"
    main.write_text('use "./secret.txt"\n')
    status, found, out = check(main)
    assert status == 1 and [d["code"] for d in found] == ["VH118"]
    assert "SECRET" not in out
    main.write_text('use "../../../../../../etc/passwd"\n')
    status, found, out = check(main)
    assert [d["code"] for d in found] == ["VH118"] and "root:" not in out


def test_relative_use_stays_in_the_project(tmp_path):
    project = tmp_path / "project"
    (project / "src").mkdir(parents=True)
    (project / "pyproject.toml").write_text("")
    (tmp_path / "outside.vh").write_text(SK)
    (project / "lib.vh").write_text(SK)
    main = project / "src" / "main.vh"
    main.write_text('use "../lib.vh"\n')  # up, but still inside the project
    assert check(main)[0] == 0
    main.write_text('use "../../outside.vh"\n')
    status, found, _ = check(main)
    assert status == 1 and [d["code"] for d in found] == ["VH119"]
    assert found[0]["help"] and (found[0]["line"], found[0]["column"]) == (1, 5)
    # VHPATH allows it
    assert check(main, env={"VHPATH": str(tmp_path)})[0] == 0
    # an absolute path is explicit, and allowed
    main.write_text(f'use "{tmp_path / "outside.vh"}"\n')
    assert check(main)[0] == 0


def test_without_a_project_marker_the_main_files_folder_is_the_project(tmp_path):
    (tmp_path / "sub").mkdir()
    (tmp_path / "shared.vh").write_text(SK)
    (tmp_path / "sub" / "a.vh").write_text('use "../shared.vh"\n')  # back into the main folder: fine
    main = tmp_path / "main.vh"
    main.write_text('use "./sub/a.vh"\n')
    if not any((p / m).exists() for p in [tmp_path, *tmp_path.parents] for m in (".git", "pyproject.toml", "vhc.toml")):
        assert check(main)[0] == 0
        main.write_text('use "../elsewhere.vh"\n')
        assert [d["code"] for d in check(main)[1]] == ["VH119"]
