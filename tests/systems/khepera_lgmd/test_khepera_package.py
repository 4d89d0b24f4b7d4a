"""The khepera_lgmd package imports light: its names load on first use."""

from __future__ import annotations

import subprocess
import sys


def test_importing_the_package_loads_no_mujoco():
    code = (
        "import sys, bioavoid.systems.khepera_lgmd as k, bioavoid.systems.khepera_lgmd.config; "
        "print('mujoco' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_its_names_load_on_first_use():
    import bioavoid.systems.khepera_lgmd as package
    from bioavoid.systems.khepera_lgmd.env import KheperaLgmdEnv

    assert package.KheperaLgmdEnv is KheperaLgmdEnv
    assert callable(package.build_world) and callable(package.panorama)
    try:
        package.Missing  # noqa: B018
    except AttributeError as exc:
        assert "Missing" in str(exc)
    else:
        raise AssertionError("an unknown name must raise AttributeError")


def test_it_registers_the_system_and_its_env_after_the_hexapod():
    import gymnasium as gym
    from bioavoid.systems import get, systems
    from bioavoid.systems.khepera_lgmd import SYSTEM, RunConfig
    from bioavoid.systems.khepera_lgmd.env import MAX_EPISODE_STEPS

    assert list(systems())[:2] == ["hexapod", "khepera-lgmd"]
    assert get("khepera-lgmd") is SYSTEM and SYSTEM.config is RunConfig
    spec = gym.spec("bioavoid/KheperaLgmd-v0")
    assert spec.entry_point == "bioavoid.systems.khepera_lgmd.env:KheperaLgmdEnv"
    assert spec.max_episode_steps == MAX_EPISODE_STEPS == 64
