"""tstn.evaluate against `tstn evaluate` on the same small dataset."""
import json

import pytest

import tstn


@pytest.fixture(scope="module")
def dataset(tmp_path_factory, run_cli):
    folder = tmp_path_factory.mktemp("evaluate") / "small"
    run_cli("generate", "--identities", "2+2", "--motions", "walk", "wave", "--frames", "8", "--out", folder)
    return folder


def test_the_table_is_the_commands(dataset, run_cli, tmp_path):
    run_cli("evaluate", "--data", dataset, "dt", "--splits", "val", "--pairs", "2", "--heat-maps", "0",
            "--out", tmp_path / "cli")
    cli = json.loads((tmp_path / "cli" / "table.json").read_text())
    mine = tstn.evaluate(dataset, ["dt"], splits="val", pairs=2, heat_map_triples=0)
    assert mine["methods"] == cli["methods"] == ["dt", "pose-copy", "identity-copy"]
    assert mine["splits"] == cli["splits"] and len(mine["splits"]) == 1
    split = mine["splits"][0]
    assert [r["metric"] for r in mine["rows"]] == [r["metric"] for r in cli["rows"]]
    for row, cli_row in zip(mine["rows"], cli["rows"]):
        if "time" in row["metric"].lower() or row["unit"] in ("ms", "s"):
            continue  # timings differ from run to run
        for method in mine["methods"]:
            a, b = row["values"][method][split], cli_row["values"][method][split]
            assert (a is None and b is None) or a == pytest.approx(b, rel=1e-9), (row["metric"], method)
    rmsd = next(r for r in mine["rows"] if "RMSD" in r["metric"])
    assert rmsd["values"]["dt"][split] < rmsd["values"]["pose-copy"][split]


def test_a_failed_column_raises_as_the_command_exits_1(dataset, tmp_path, run_cli):
    model = tmp_path / "corrupt.pt"
    model.write_bytes(b"not a checkpoint" * 100)
    assert run_cli("evaluate", "--data", dataset, f"tstn:{model}", "--splits", "val", "--pairs", "1",
                   check=False).returncode == 1
    with pytest.raises(tstn.Error, match="failed") as caught:
        tstn.evaluate(dataset, f"tstn:{model}", splits="val", pairs=1)  # one column as a string
    assert caught.value.table["methods"][0].startswith("tstn")


def test_a_missing_dataset_is_an_error(tmp_path):
    with pytest.raises(tstn.Error, match="missing|no such|not found"):
        tstn.evaluate(tmp_path / "nothing", ["dt"])
