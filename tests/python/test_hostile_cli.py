"""Hostile command lines (issue 20.6): every refusal names the option (or the file) and is
true, exit 2, one error line, nothing written.

- `generate --seed` -1, 2^64 and 1e23 used to run with seed 2^64 - 1;
- `generate --fibres 100000000` blamed `--max-draws ... -1474835480`, an option not given;
- `generate --linear-solver 'bogus}'` exited 0 with a model file the reader rejects;
- `sectio plot` on a folder with a garbage result.json printed a Python traceback.

Called by ctest as: python3 test_hostile_cli.py <sectio binary> <source dir>
(also runs under pytest with SECTIO_BINARY set).
"""
import os
import subprocess
import sys
import tempfile

if __name__ == "__main__":
    SECTIO = sys.argv[1]
else:
    SECTIO = os.environ.get("SECTIO_BINARY", "sectio")


def run(args, cwd):
    return subprocess.run([SECTIO] + args, cwd=cwd, capture_output=True, text=True, timeout=120)


def error_lines(p):
    return [l for l in p.stderr.splitlines() if l and not l.startswith("Run with --help")]


def check_generate_refused(option_args, option, fragment):
    with tempfile.TemporaryDirectory() as tmp:
        fibres = [] if "--fibres" in option_args else ["-n", "5"]
        p = run(["generate", "network", "-q", "-o", "net.yaml"] + fibres + option_args, tmp)
        assert p.returncode == 2, (option_args, p.returncode, p.stderr)
        lines = error_lines(p)
        assert len(lines) == 1, (option_args, p.stderr)
        # CLI11's own check, or the generator's ("sectio generate network: --fibres: ...")
        assert (lines[0].startswith(option + ":") or
                lines[0].startswith("sectio generate network: " + option + ":")), \
            (option_args, lines[0])
        assert fragment in lines[0], (option_args, lines[0])
        assert not os.path.exists(os.path.join(tmp, "net.yaml")), option_args
        assert p.stdout == "", p.stdout


def test_seed_out_of_range_is_refused_with_the_range():
    for seed in ["-1", "18446744073709551616", "1e23", "99999999999999999999999"]:
        check_generate_refused(["--seed=" + seed], "--seed",
                               "expected an integer in 0..18446744073709551615, got " + seed)


def test_seed_at_the_top_of_the_range_is_taken():
    with tempfile.TemporaryDirectory() as tmp:
        p = run(["generate", "network", "-n", "5", "-q", "--seed", "18446744073709551615"], tmp)
        # five fibres do not connect the grips: the generator's own message, with the seed
        assert "seed 18446744073709551615" in p.stderr, p.stderr


def test_too_many_fibres_are_refused_at_fibres():
    # was: "--max-draws: expected a positive integer, got -1474835480" (an option not given)
    check_generate_refused(["--fibres", "100000000"], "--fibres", "expected at most 50,000 fibres")


def test_linear_solver_the_reader_refuses_is_refused_by_generate():
    for bad in ["bogus}", "umfpack}", "LU"]:
        check_generate_refused(["--linear-solver", bad], "--linear-solver", bad + " not in")


def test_plot_of_a_garbage_result_is_one_line_naming_the_file():
    garbage = ["xx", "[]", '{"format": "sectio-result", "steps": [1], "final_state": [{"x": 1}]}',
               '{"format": "sectio-result", "steps": "s", "final_state": 3}']
    for text in garbage + [b"\xff\xfe\x00"]:
        with tempfile.TemporaryDirectory() as tmp:
            folder = os.path.join(tmp, "res")
            os.mkdir(folder)
            mode = "wb" if isinstance(text, bytes) else "w"
            with open(os.path.join(folder, "result.json"), mode) as f:
                f.write(text)
            p = run(["plot", folder], tmp)
            assert p.returncode == 2, (text, p.returncode, p.stderr)
            lines = p.stderr.strip().splitlines()
            assert len(lines) == 1 and "Traceback" not in p.stderr, (text, p.stderr)
            assert lines[0].startswith("sectio plot: error: " + os.path.join(folder, "result.json")), \
                (text, lines[0])


if __name__ == "__main__":
    failures = []
    for name, fn in sorted(globals().items()):
        if name.startswith("test_") and callable(fn):
            try:
                fn()
                print(f"ok   {name}")
            except AssertionError as e:
                failures.append(f"{name}: {e}")
                print(f"FAIL {name}: {e}")
    sys.exit(1 if failures else 0)
