# SPDX-License-Identifier: MIT
"""The .pyi stubs against the package they describe: every call's
parameters, and the keyword options under the names the library takes."""

import ast
import inspect
import pathlib

import pytest

import wardtone
import wardtone.dask

PACKAGE = pathlib.Path(wardtone.__file__).parent


def stub(name):
    return ast.parse((PACKAGE / name).read_text())


def parameters(arguments):
    names = [a.arg for a in arguments.posonlyargs + arguments.args + arguments.kwonlyargs]
    names += ["**" + arguments.kwarg.arg] if arguments.kwarg else []
    return [name for name in names if name not in ("self", "cls")]


@pytest.mark.parametrize("module, name", [(wardtone, "__init__.pyi"), (wardtone.dask, "dask.pyi")])
def test_every_call_of_the_stub_has_the_packages_parameters(module, name):
    tree = stub(name)
    checked = 0
    for node in tree.body:
        methods = [(None, node)] if isinstance(node, ast.FunctionDef) else []
        if isinstance(node, ast.ClassDef) and hasattr(module, node.name):
            methods = [(node.name, item) for item in node.body if isinstance(item, ast.FunctionDef)]
        for owner, function in methods:
            target = getattr(getattr(module, owner), function.name) if owner else getattr(module, function.name)
            if isinstance(target, property) or not callable(target) or function.name == "to_dict":
                continue
            runtime = [("**" if p.kind == p.VAR_KEYWORD else "") + p.name
                       for p in inspect.signature(target).parameters.values() if p.name not in ("self", "cls")]
            assert parameters(function.args) == runtime, (owner, function.name)
            checked += 1
    assert checked >= 3
    public = {node.name for node in tree.body if isinstance(node, (ast.FunctionDef, ast.ClassDef))}
    assert set(module.__all__) <= public


def test_the_stubs_keyword_options_are_the_names_the_library_takes():
    fields = {node.name: {item.target.id.replace("_", "-") for item in node.body if isinstance(item, ast.AnnAssign)}
              for node in stub("__init__.pyi").body if isinstance(node, ast.ClassDef)}
    native = wardtone._wardtone
    assert fields["_Settings"] == set(native._setting_names())
    assert fields["_ReaderOptions"] == set(native._reader_names()) - {"part", "layer"}
    assert fields["_ConvertOptions"] == set(native._output_names())
