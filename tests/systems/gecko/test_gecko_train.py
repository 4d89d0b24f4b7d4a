"""bioavoid train gecko without the trainer: the recipe's checks, the shipped recipe
file, the label reader, and the error that names the missing extra."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest
from bioavoid.config import load_config
from bioavoid.errors import ConfigError
from bioavoid.systems import get
from bioavoid.systems.gecko.train import TrainConfig, read_labels, train

RECIPES = Path(__file__).parents[3] / "python/bioavoid/systems/gecko/recipes"


def test_the_defaults_are_table_4():
    c = TrainConfig()
    assert (c.optimizer, c.lr0, c.momentum, c.batch, c.epochs) == ("Adam", 0.01, 0.937, 16, 100)


def test_the_shipped_recipe_is_a_valid_config():
    c = load_config(TrainConfig, RECIPES / "detector.toml", "gecko")
    assert c.architecture == "yolov5.yaml" and c.export_size == (224, 320)
    assert not c.init  # from random weights
    assert get("gecko").train_config is TrainConfig


def test_a_missing_init_file_is_named_before_anything_runs(tmp_path):
    with pytest.raises(ConfigError) as info:
        train(TrainConfig(images=10, epochs=1, init=str(tmp_path / "none.pt")), tmp_path / "o")
    assert info.value.field == "init"
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize(
    ("field", "value"),
    [("images", 5), ("epochs", 0), ("batch", 0), ("imgsz", 300), ("export_size", (224,)),
     ("export_size", (200, 320)), ("depth", 0.0), ("width", 3.0), ("lr0", 0.0),
     ("momentum", 1.0)],
)  # fmt: skip
def test_bad_recipe_values_name_their_field(field, value):
    with pytest.raises(ConfigError) as info:
        TrainConfig(**{field: value})
    assert info.value.field == field


def test_read_labels(tmp_path):
    p = tmp_path / "a.txt"
    p.write_text("0 0.5 0.5 0.25 0.5\n\n7 0.1 0.2 0.2 0.4\n")
    boxes = read_labels(p, (200, 320))
    assert [b.cls for b in boxes] == ["chair", "vehicle"]
    b = boxes[0]
    assert (b.x0, b.y0, b.x1, b.y1) == pytest.approx((120.0, 50.0, 200.0, 150.0))
    assert boxes[1].x0 == pytest.approx(0.0) and boxes[1].y1 == pytest.approx(80.0)
    for bad in ("0 0.5 0.5 0.2", "9 0.5 0.5 0.2 0.2", "x 0.5 0.5 0.2 0.2", "0 0.5 0.5 0.2 0.2 1"):
        p.write_text(bad + "\n")
        with pytest.raises(ValueError, match="a.txt:1"):
            read_labels(p, (200, 320))


def test_without_the_trainer_the_error_names_the_extra(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "ultralytics", None)
    with pytest.raises(ImportError, match=r"bioavoid\[yolo\].*AGPL-3.0"):
        train(TrainConfig(images=10, epochs=1), tmp_path)
    assert not any(tmp_path.iterdir())  # nothing rendered before the check


def test_the_cli_reports_the_missing_trainer(tmp_path, monkeypatch, capsys):
    from bioavoid.cli import main

    monkeypatch.setitem(sys.modules, "ultralytics", None)
    assert main(["train", "gecko", "--out", str(tmp_path), "--images", "10"]) != 0
    assert "bioavoid[yolo]" in capsys.readouterr().err
