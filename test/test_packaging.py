"""The package as a ROS 2 install sees it: the launch files, package.xml and setup.py agree.

launch and launch_ros do not install here, so the launch files are read as data: the YAML one
with pyyaml, the Python one with ast (it is never imported).  Every executable, parameter and
file they name must be one the package has and installs."""
import ast
import os
import re
import runpy
import xml.etree.ElementTree as ET
from unittest import mock

import pytest
import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
PACKAGE = "vbvfe_ros"
LAUNCH_YAML = os.path.join(ROOT, "launch", "sim.launch.yaml")
LAUNCH_PY = os.path.join(ROOT, "launch", "sim.launch.py")
#: what an installed path looks like: $(find-pkg-share vbvfe_ros) is <prefix>/share/vbvfe_ros
SHARE = f"share/{PACKAGE}"
#: the arguments both launch files declare
ARGS = {"namespace", "use_sim_time", "params_file", "mission", "scenario"}
#: the attributes launch_yaml/launch_ros take on each action used (launch_ros Node.parse,
#: launch Action.parse, DeclareLaunchArgument.parse, SetLaunchConfiguration.parse)
ATTRIBUTES = {
    "arg": {"name", "default", "description", "choice"},
    "let": {"name", "value"},
    "node": {"pkg", "exec", "name", "namespace", "output", "param", "remap", "args",
             "ros_args", "exec_name", "env", "if", "unless", "respawn", "respawn_delay"},
}
#: parameters rclpy itself declares in every node
ROS_OWN = {"use_sim_time"}


@pytest.fixture(scope="module")
def setup_kwargs():
    """What setup.py hands setuptools.setup (run with setup() replaced, in the source tree)."""
    seen = {}
    cwd = os.getcwd()
    os.chdir(ROOT)
    try:
        with mock.patch("setuptools.setup", lambda **kw: seen.update(kw)):
            runpy.run_path(os.path.join(ROOT, "setup.py"), run_name="__main__")
    finally:
        os.chdir(cwd)
    return seen


@pytest.fixture(scope="module")
def installed(setup_kwargs):
    """{installed path relative to the prefix: source path} of setup.py's data_files."""
    out = {}
    for dest, files in setup_kwargs["data_files"]:
        for f in files:
            out[f"{dest}/{os.path.basename(f)}"] = f
    return out


@pytest.fixture(scope="module")
def executables(setup_kwargs):
    return {line.split("=")[0].strip() for line in setup_kwargs["entry_points"]["console_scripts"]}


def _params_file_keys():
    with open(os.path.join(ROOT, "config", "sim_node.yaml")) as f:
        return set(yaml.safe_load(f)["/**"]["ros__parameters"])


def _declared_parameters(module_path):
    """The names a node module declares (node.declare_parameter("name", ...))."""
    with open(module_path) as f:
        tree = ast.parse(f.read())
    return {call.args[0].value for call in ast.walk(tree)
            if isinstance(call, ast.Call) and isinstance(call.func, ast.Attribute)
            and call.func.attr == "declare_parameter" and call.args
            and isinstance(call.args[0], ast.Constant)}


def node_parameters(executable):
    """The parameter names an executable of the package takes."""
    if executable == "sim_node":
        return _params_file_keys() | ROS_OWN
    path = os.path.join(ROOT, "vbvfe_ros", "node", f"{executable}.py")
    return _declared_parameters(path) | ROS_OWN


# --- the YAML launch file -----------------------------------------------------------------
@pytest.fixture(scope="module")
def yaml_actions():
    """[(kind, attributes)] of launch/sim.launch.yaml, in order."""
    with open(LAUNCH_YAML) as f:
        doc = yaml.safe_load(f)
    assert list(doc) == ["launch"]
    actions = []
    for entry in doc["launch"]:
        assert isinstance(entry, dict) and len(entry) == 1, entry
        (kind, attrs), = entry.items()
        actions.append((kind, attrs))
    return actions


SUBST = re.compile(r"\$\((\S+)(?: ([^)]*))?\)")


def resolve(text, values):
    """A launch string with $(find-pkg-share vbvfe_ros) made the installed share path and each
    $(var NAME) its value in `values`; any other substitution fails the test."""
    def one(m):
        kind, arg = m.group(1), (m.group(2) or "").strip()
        if kind == "find-pkg-share":
            assert arg == PACKAGE, m.group(0)
            return SHARE
        assert kind == "var", f"unexpected substitution {m.group(0)}"
        assert arg in values, f"$(var {arg}) before it is declared"
        return values[arg]
    text = str(text)
    for _ in range(10):                 # a value may hold substitutions itself
        text, done = SUBST.sub(one, text), text
        if text == done:
            return text
    raise AssertionError(f"substitutions do not end: {text}")


def yaml_configurations(actions):
    """{name: value} of every arg (its default) and let, each resolved with those before it."""
    values = {}
    for kind, attrs in actions:
        if kind == "arg":
            values[attrs["name"]] = resolve(attrs.get("default", ""), values)
        elif kind == "let":
            values[attrs["name"]] = resolve(attrs["value"], values)
    return values


def test_the_yaml_launch_file_uses_only_the_attributes_of_its_actions(yaml_actions):
    kinds = [kind for kind, _ in yaml_actions]
    assert set(kinds) == {"arg", "let", "node"}, kinds
    for kind, attrs in yaml_actions:
        unknown = set(attrs) - ATTRIBUTES[kind]
        assert not unknown, (kind, unknown)
    names = [attrs["name"] for kind, attrs in yaml_actions if kind == "arg"]
    assert set(names) == ARGS and len(names) == len(ARGS)


def test_the_yaml_launch_file_names_only_what_the_package_has_and_installs(
        yaml_actions, executables, installed):
    values = yaml_configurations(yaml_actions)
    nodes = {attrs["exec"]: attrs for kind, attrs in yaml_actions if kind == "node"}
    assert set(nodes) == {"sim_node", "mission_node"}
    for exe, attrs in nodes.items():
        assert attrs["pkg"] == PACKAGE
        assert exe in executables, exe
        assert attrs["name"] == exe
        assert attrs["namespace"] == "$(var namespace)"
        files, names = [], []
        for p in attrs.get("param", []):
            if "from" in p:
                files.append(resolve(p["from"], values))
            else:
                names.append(p["name"])
                resolve(p["value"], values)                 # every $(var) is declared
        assert set(names) <= node_parameters(exe), (exe, set(names) - node_parameters(exe))
        assert "use_sim_time" in names
        for f in files:
            assert f in installed, f"{f} is not installed (setup.py data_files)"
        if exe == "sim_node":
            assert files == [f"{SHARE}/config/sim_node.yaml"]
            assert "if" not in attrs
    assert nodes["mission_node"]["if"] == "$(var mission)"
    # the defaults that are files are files the package installs, from the source tree
    for name in ("params_file", "scenario"):
        assert values[name] in installed, values[name]
        assert os.path.isfile(os.path.join(ROOT, installed[values[name]]))
    assert values["namespace"] == "" and values["mission"] == "false"
    assert values["use_sim_time"] == "true"


# --- the Python launch file ---------------------------------------------------------------
@pytest.fixture(scope="module")
def py_tree():
    with open(LAUNCH_PY) as f:
        return ast.parse(f.read(), LAUNCH_PY)


def _calls(tree, name):
    return [c for c in ast.walk(tree) if isinstance(c, ast.Call)
            and isinstance(c.func, ast.Name) and c.func.id == name]


def _kw(call):
    return {k.arg: k.value for k in call.keywords}


def _constants(tree):
    """Module-level NAME = "string" assignments."""
    return {t.id: node.value.value for node in tree.body if isinstance(node, ast.Assign)
            for t in node.targets if isinstance(t, ast.Name)
            and isinstance(node.value, ast.Constant)}


def _launch_configurations(tree):
    """{variable name: launch configuration name} of NAME = LaunchConfiguration("...")."""
    return {t.id: node.value.args[0].value for node in ast.walk(tree)
            if isinstance(node, ast.Assign) and isinstance(node.value, ast.Call)
            and isinstance(node.value.func, ast.Name)
            and node.value.func.id == "LaunchConfiguration"
            for t in node.targets if isinstance(t, ast.Name)}


def py_value(node, tree):
    """A launch value as the YAML file writes it: "string", "$(var NAME)" for a
    LaunchConfiguration, "$(find-pkg-share PKG)" for FindPackageShare, "/"-joined parts for
    PathJoinSubstitution."""
    consts, configs = _constants(tree), _launch_configurations(tree)
    shares = {t.id: n.value for n in ast.walk(tree) if isinstance(n, ast.Assign)
              and isinstance(n.value, ast.Call) and isinstance(n.value.func, ast.Name)
              and n.value.func.id == "FindPackageShare" for t in n.targets}

    def value(n):
        if isinstance(n, ast.Constant):
            return n.value
        if isinstance(n, ast.Name):
            if n.id in consts:
                return consts[n.id]
            if n.id in configs:
                return f"$(var {configs[n.id]})"
            if n.id in shares:
                return value(shares[n.id])
        if isinstance(n, ast.Call) and isinstance(n.func, ast.Name):
            if n.func.id == "LaunchConfiguration":
                return f"$(var {value(n.args[0])})"
            if n.func.id == "FindPackageShare":
                return f"$(find-pkg-share {value(n.args[0])})"
            if n.func.id == "PathJoinSubstitution":
                return "/".join(value(e) for e in n.args[0].elts)
        raise AssertionError(f"cannot read {ast.dump(n)}")
    return value(node)


def test_the_python_launch_file_imports_only_launch_and_defines_the_entry_point(py_tree):
    imported = {}
    for node in ast.walk(py_tree):
        if isinstance(node, ast.Import):
            raise AssertionError(f"import {[a.name for a in node.names]}: use from-imports")
        if isinstance(node, ast.ImportFrom):
            imported.update({a.name: node.module for a in node.names})
    # the documented homes of each name (launch and launch_ros API)
    assert imported == {
        "LaunchDescription": "launch",
        "DeclareLaunchArgument": "launch.actions",
        "IfCondition": "launch.conditions",
        "LaunchConfiguration": "launch.substitutions",
        "PathJoinSubstitution": "launch.substitutions",
        "Node": "launch_ros.actions",
        "FindPackageShare": "launch_ros.substitutions",
    }, imported
    functions = [n.name for n in py_tree.body if isinstance(n, ast.FunctionDef)]
    assert "generate_launch_description" in functions


def test_the_python_launch_file_launches_what_the_yaml_one_does(
        py_tree, yaml_actions, executables, installed):
    declared = {}
    for call in _calls(py_tree, "DeclareLaunchArgument"):
        kw = _kw(call)
        declared[py_value(call.args[0], py_tree)] = py_value(kw["default_value"], py_tree)
    assert set(declared) == ARGS
    yaml_args = {a["name"]: a.get("default", "") for k, a in yaml_actions if k == "arg"}
    yaml_values = yaml_configurations(yaml_actions)
    for name, default in declared.items():    # the same defaults, once resolved
        assert resolve(default, {}) == resolve(yaml_args[name], yaml_values), name
    for used in _launch_configurations(py_tree).values():
        assert used in declared, used
    nodes = {}
    for call in _calls(py_tree, "Node"):
        kw = _kw(call)
        exe = py_value(kw["executable"], py_tree)
        assert py_value(kw["package"], py_tree) == PACKAGE
        assert exe in executables
        assert py_value(kw["name"], py_tree) == exe
        assert py_value(kw["namespace"], py_tree) == "$(var namespace)"
        files, names = [], []
        for p in kw["parameters"].elts:
            if isinstance(p, ast.Dict):
                names += [k.value for k in p.keys]
                for v in p.values:
                    resolve(py_value(v, py_tree), declared)
            else:
                files.append(resolve(py_value(p, py_tree), declared))
        assert set(names) <= node_parameters(exe), (exe, names)
        condition = kw.get("condition")
        nodes[exe] = (files, set(names),
                      None if condition is None else
                      (condition.func.id, py_value(condition.args[0], py_tree)))
    yaml_nodes = {}
    for kind, attrs in yaml_actions:
        if kind == "node":
            params = attrs.get("param", [])
            files = [resolve(p["from"], yaml_values) for p in params if "from" in p]
            names = {p["name"] for p in params if "name" in p}
            condition = ("IfCondition", attrs["if"]) if "if" in attrs else None
            yaml_nodes[attrs["exec"]] = (files, names, condition)
    assert nodes == yaml_nodes
    for files, _, _ in nodes.values():
        assert all(f in installed for f in files), files


def test_setup_installs_both_launch_files_to_the_share_directory(installed):
    for path in (LAUNCH_YAML, LAUNCH_PY):
        assert f"{SHARE}/launch/{os.path.basename(path)}" in installed


# --- package.xml --------------------------------------------------------------------------
#: setup.py's install_requires and the package.xml key each one is (rosdep keys; mcap has
#: none, so its pip name)
ROSDEP = {"numpy": "python3-numpy", "numba": "python3-numba", "scipy": "python3-scipy",
          "mcap": "mcap", "mcap-ros2-support": "mcap-ros2-support", "pyyaml": "python3-yaml",
          "matplotlib": "python3-matplotlib"}


def _package_xml():
    root = ET.parse(os.path.join(ROOT, "package.xml")).getroot()
    return root, {e.tag: [x.text for x in root.findall(e.tag)] for e in root}


def test_package_xml_names_every_dependency_the_code_has(setup_kwargs):
    root, tags = _package_xml()
    assert root.get("format") == "3" and tags["name"] == [PACKAGE]
    assert tags["version"] == [setup_kwargs["version"]]
    assert root.find("export/build_type").text == "ament_python"
    exec_depends = set(tags["exec_depend"])
    for requirement in setup_kwargs["install_requires"]:
        assert ROSDEP[requirement] in exec_depends, requirement
    # every ROS interface package the code names: imports and "pkg/msg/Type" strings
    used = set()
    pattern = re.compile(r"\b(\w+_msgs|\w+_interfaces)(?:\.msg\b|/msg/)")
    for folder, _, files in os.walk(os.path.join(ROOT, "vbvfe_ros")):
        for name in files:
            if name.endswith(".py"):
                with open(os.path.join(folder, name)) as f:
                    used |= set(pattern.findall(f.read()))
    assert {"geometry_msgs", "std_msgs", "rosgraph_msgs", "diagnostic_msgs"} <= used
    assert used <= exec_depends, used - exec_depends
    assert {"rclpy", "ament_index_python", "launch", "launch_ros", "launch_yaml"} <= exec_depends
