"""Typed options: YAML loading, type and range errors that name the field, and the
shipped config files agreeing with the thesis values."""
import dataclasses
import math

import pytest

from active_object_search import config_path
from active_object_search.core import options
from active_object_search.core.params import (ParameterError, from_dict, load_options,
                                              load_yaml, param)


@dataclasses.dataclass(frozen=True)
class Demo:
    rate: float = param(5.0, "Hz", lo=0.0, lo_open=True)
    count: int = param(3, lo=1, hi=10)
    name: str = param("x")
    flag: bool = param(False)


def test_defaults_and_values():
    d = from_dict(Demo, {"rate": 2, "count": 10, "flag": True})
    assert d == Demo(rate=2.0, count=10, name="x", flag=True)
    assert isinstance(d.rate, float)


@pytest.mark.parametrize("values, pattern", [
    ({"rate": 0.0}, r"Demo.rate: expected > 0.0, got 0.0"),
    ({"count": 11}, r"Demo.count: expected <= 10, got 11"),
    ({"count": 2.5}, r"Demo.count: expected an integer"),
    ({"rate": "fast"}, r"Demo.rate: expected a number"),
    ({"flag": 1}, r"Demo.flag: expected true or false"),
    ({"rate": float("nan")}, r"Demo.rate: NaN"),
    ({"speed": 1.0}, r"unknown parameter\(s\) speed"),
])
def test_errors_name_the_field(values, pattern):
    with pytest.raises(ParameterError, match=pattern):
        from_dict(Demo, values)


def test_yaml_sections(tmp_path):
    f = tmp_path / "p.yaml"
    f.write_text("demo:\n  rate: 7.5\n")
    assert load_options(Demo, str(f), "demo").rate == 7.5
    with pytest.raises(ParameterError, match="no section 'other'"):
        load_options(Demo, str(f), "other")
    f.write_text("- a\n- b\n")
    with pytest.raises(ParameterError, match="mapping at the top level"):
        load_yaml(str(f))
    f.write_text("demo: [unclosed\n")
    with pytest.raises(ParameterError, match="not valid YAML"):
        load_yaml(str(f))
    with pytest.raises(ParameterError, match="cannot read"):
        load_yaml(str(tmp_path / "missing.yaml"))


def test_shipped_files_equal_defaults():
    # The YAML files are what nodes load; the dataclass defaults are what cores and tests
    # use. Both must carry the same (thesis) values.
    mapping, switch, attrs = options.load_mapping()
    assert (mapping, switch, attrs) == (options.MappingOptions(), options.MapSwitchOptions(),
                                        options.RoomAttributeOptions())
    robot, high, low, search = options.load_planning()
    assert (robot, high, low, search) == (options.RobotOptions(),
                                          options.HighLevelPlannerOptions(),
                                          options.LowLevelPlannerOptions(),
                                          options.SearchOptions())


def test_thesis_values():
    mapping, switch, attrs = options.load_mapping()
    robot, high, low, search = options.load_planning()
    assert (switch.beyond_threshold, switch.max_distance) == (0.2, 1.0)        # 6.5.2
    assert (attrs.n_adj_corridor, attrs.n_adj_other) == (6.0, 1.2)            # 5.5.7
    assert search.update_count_threshold == 20 and search.seen_range == 2.2   # 6.7.4
    assert search.service_every == 5                                         # 6.7.4
    assert low.high_confidence == 0.9 and low.doorway_goal_distance == 0.5    # 6.4.3, 6.7.1
    assert robot.max_vel_theta == pytest.approx(math.radians(180))           # 5.2
    assert (robot.camera_min_range, robot.camera_max_range) == (0.55, 3.5)    # 5.2
    assert robot.laser_fov_deg / robot.laser_resolution_deg == pytest.approx(666.67, abs=0.01)


def test_every_field_documents_its_section():
    for cls in (options.RobotOptions, options.MappingOptions, options.MapSwitchOptions,
                options.RoomAttributeOptions, options.HighLevelPlannerOptions,
                options.LowLevelPlannerOptions, options.SearchOptions):
        for f in dataclasses.fields(cls):
            assert f.metadata.get("section"), "%s.%s has no thesis section" % (cls.__name__, f.name)


def test_cross_field_checks():
    with pytest.raises(ParameterError, match="beyond_threshold"):
        from_dict(options.MapSwitchOptions, {"beyond_threshold": 1.0, "max_distance": 1.0})
    with pytest.raises(ParameterError, match="method"):
        from_dict(options.HighLevelPlannerOptions, {"method": "random"})
    with pytest.raises(ParameterError, match="exhaustion"):
        from_dict(options.SearchOptions, {"exhaustion": "counts"})
    with pytest.raises(ParameterError, match="exhausted_miss_probability"):
        from_dict(options.SearchOptions, {"exhausted_miss_probability": 1.0})
    with pytest.raises(ParameterError, match="tilt band"):
        from_dict(options.RobotOptions, {"camera_min_tilt_deg": -40.0})


def test_config_path_points_into_package():
    assert config_path("mapping.yaml").endswith("config/mapping.yaml")


def test_parameters_doc_is_current():
    from active_object_search import PACKAGE_ROOT
    import os
    text = open(os.path.join(PACKAGE_ROOT, "docs", "parameters.md")).read()
    generated = text.split("<!-- BEGIN GENERATED -->\n", 1)[1].split("<!-- END GENERATED -->", 1)[0]
    assert generated == options.parameter_tables(), \
        "docs/parameters.md is stale: regenerate it with python -m active_object_search.core.options"
