"""hairvtk.values: text -> parameter values, one line naming the option and the value on error."""

import ast
import subprocess
import sys
from pathlib import Path

import pytest

from hairvtk import values
from hairvtk.values import (
    TextError,
    param_changes,
    parse_bytes,
    parse_camera,
    parse_color,
    parse_int,
    parse_window_size,
)


@pytest.mark.parametrize("text, rgb", [
    ("white", (1.0, 1.0, 1.0)),
    ("SaddleBrown", (139 / 255, 69 / 255, 19 / 255)),
    ("saddle_brown", (139 / 255, 69 / 255, 19 / 255)),  # case, spaces and underscores
    ("tab:brown", (140 / 255, 86 / 255, 75 / 255)),    # matplotlib's names
    ("#fff", (1.0, 1.0, 1.0)),
    ("#F80", (1.0, 136 / 255, 0.0)),
    ("#1040c0", (16 / 255, 64 / 255, 192 / 255)),
    ("0.2,0.3,0.4", (0.2, 0.3, 0.4)),
    (" 0, 1 ,0 ", (0.0, 1.0, 0.0)),
    ("1,1,1", (1.0, 1.0, 1.0)),                          # 0 to 1: never read as 0-255
])
def test_colours_read(text, rgb):
    assert parse_color(text, "--color") == pytest.approx(rgb)


@pytest.mark.parametrize("text", ["#12345", "#1234", "#12345678", "#ggg", "12345", "ff8000", "#",
                                  "0.2,0.3", "0.2,0.3,0.4,1", "1.5,0,0", "-0.1,0,0", "nan,0,0",
                                  "inf,0,0", "a,b,c", "plaid", "bad", "", " ", "x" * 1000])
def test_anything_else_is_refused_naming_the_option_and_the_value(text):
    with pytest.raises(TextError) as error:
        parse_color(text, "--base-color")
    message = str(error.value)
    assert message.startswith("--base-color must be a colour (") and "\n" not in message
    assert repr(text)[:40] in message or "..." in message


def test_0_255_triples_say_how_to_write_them():
    with pytest.raises(TextError, match=r"got '255,128,0'; 0-255 values are written '#ff8000'"):
        parse_color("255,128,0", "--color")


@pytest.mark.parametrize("value", [None, 3, (1, 0, 0), ["red"]])
def test_only_text_is_read(value):
    with pytest.raises(TextError, match="--color must be a colour"):
        parse_color(value, "--color")


def test_a_text_error_is_a_value_error():
    assert issubclass(TextError, ValueError)


def test_parameter_texts():
    assert param_changes({"parts": "1e1", "thickness": "0.5", "density_map": "none",
                          "modifiers": ["none"]}) == {"parts": 10, "thickness": 0.5,
                                                      "density_map": None, "modifiers": ()}
    with pytest.raises(TextError, match=r"^--parts must be an integer, got '2.5'$"):
        param_changes({"parts": "2.5"})
    with pytest.raises(TextError, match=r"^--strands-per-cluster must be an integer, got True$"):
        parse_int(True, "--strands-per-cluster")
    with pytest.raises(TextError, match="unknown parameter"):
        param_changes({"colour": "red"})
    assert parse_bytes("1.5k", "--max-memory") == 1536.0
    assert parse_window_size(["320", "240"]) == (320, 240)
    with pytest.raises(TextError, match=r"--window-size must be two integers W H .*got '320'"):
        parse_window_size(["320"])
    assert parse_camera(["10", "20", "1.5"]) == (10.0, 20.0, 1.5)
    assert parse_camera(["cam.json"]) == "cam.json"


def test_reading_values_loads_no_vtk():
    code = ("import sys; from hairvtk import values\n"
            "values.param_changes({'parts': '3', 'max_memory': '2G'}); "
            "values.parse_color('#abc', '--color'); values.parse_color('0,0,1', '--color')\n"
            "print(sorted(m for m in sys.modules if m.split('.')[0] in "
            "('vtk', 'vtkmodules', 'pyvista')))")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            timeout=60)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "[]"
    source = Path(values.__file__).read_text(encoding="utf-8")
    assert "import argparse" not in source and "cli" not in {
        node.module for node in ast.walk(ast.parse(source)) if isinstance(node, ast.ImportFrom)}
