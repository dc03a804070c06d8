"""Errors become tstn.InvalidInput, tstn.IoError and tstn.ModelError with the command line's message."""
import pytest

import tstn


def test_the_types_sit_in_pythons_hierarchy():
    assert issubclass(tstn.InvalidInput, tstn.Error) and issubclass(tstn.InvalidInput, ValueError)
    assert issubclass(tstn.IoError, tstn.Error) and issubclass(tstn.IoError, OSError)
    assert issubclass(tstn.ModelError, tstn.Error)


def test_a_missing_file_is_an_io_error_with_the_commands_message(tmp_path, run_cli):
    path = tmp_path / "missing.obj"
    with pytest.raises(tstn.IoError) as caught:
        tstn.read_mesh(path)
    e = caught.value
    assert e.file == str(path) and e.line is None and e.frame is None
    assert str(e) in run_cli("info", path, check=False).stderr


def test_a_malformed_file_names_its_line(tmp_path, run_cli):
    path = tmp_path / "bad.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n")
    with pytest.raises(tstn.InvalidInput) as caught:
        tstn.read_mesh(path)
    assert caught.value.line == 4 and caught.value.file == str(path)
    assert str(caught.value) in run_cli("info", path, check=False).stderr


def test_a_corrupt_checkpoint_is_a_model_error(tmp_path, body, run_cli):
    model = tmp_path / "corrupt.pt"
    model.write_bytes(b"not a checkpoint" * 100)
    motion = tstn.load_motion("walk", body, seconds=0.2)
    with pytest.raises(tstn.ModelError) as caught:
        tstn.transfer(body.rest(), motion, "tstn", model=str(model))
    assert caught.value.file == str(model)
    assert str(caught.value) in run_cli("transfer", "--model", model, "--identity-beta", "0", "--motion", "walk",
                                        "--out", tmp_path / "out", check=False).stderr
    assert not (tmp_path / "out").exists()


def test_bad_arguments_are_invalid_input(body):
    with pytest.raises(tstn.InvalidInput, match="unknown method"):
        tstn.transfer(body.rest(), "walk", "no-such-method", body=body)
    with pytest.raises(tstn.InvalidInput):
        tstn.Body("no-such-body")
    with pytest.raises(tstn.InvalidInput, match="frame"):
        tstn.Sequence([[[0.0, 0.0, 0.0]], [[float("inf"), 0.0, 0.0]]])
    with pytest.raises(tstn.InvalidInput, match="splits"):
        tstn.evaluate("anywhere", ["dt"], splits=["test"])


def test_a_failed_write_leaves_nothing(tmp_path, body):
    with pytest.raises(tstn.IoError):
        tstn.write_mesh(tmp_path / "no-such-folder" / "x.ply", body.rest())
    assert list(tmp_path.iterdir()) == []


def test_the_type_stub_names_what_the_module_has():
    """tstn/__init__.pyi, which editors complete from, against the module itself."""
    import inspect
    import pathlib
    import re
    stub = (pathlib.Path(tstn.__file__).parent / "__init__.pyi").read_text()
    stubbed = set(re.findall(r"^(?:def|class) (\w+)", stub, flags=re.M)) - {
        "MethodInfo", "FrameSeries", "Comparison", "FitResult"}  # the stub's own TypedDicts
    assert stubbed == set(tstn.__all__) - {"__version__"}
    # Each function's keywords in the stub are the ones it takes.
    for name in ("transfer", "evaluate", "compare", "fit", "load_motion"):
        signature = re.search(rf"^def {name}\((.*?)\) ->", stub, flags=re.M | re.S).group(1)
        stub_args = set(re.findall(r"(\w+):", re.sub(r'"[^"]*"', '""', signature)))  # defaults' text left out
        doc = getattr(tstn, name).__doc__ or ""
        try:
            real = set(inspect.signature(getattr(tstn, name)).parameters)
        except ValueError:  # a pybind11 function: its signature is the first line of its docstring
            real = set(re.findall(r"(\w+): ", doc.splitlines()[0]))
        if name == "transfer":  # tstn.transfer passes **options on to the extension's
            real = set(re.findall(r"(\w+): ", tstn._core.transfer.__doc__.splitlines()[0]))
        assert stub_args == real, (name, stub_args ^ real)
