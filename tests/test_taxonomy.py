"""Chapter 2's taxonomy as data (§2.2, Table 2.1): counts and the text's own statements."""

import networkx as nx
import pytest

from fdes_theory import taxonomy as tx
from fdes_theory.errors import FDESValueError


def test_table_2_1_sizes():
    # Table 2.1: 20 coordination classes, 40 methods, every class used
    assert sorted(tx.CLASSES) == list(range(1, 21))
    assert len(tx.METHODS) == 40
    assert all(tx.methods_in(k) for k in tx.CLASSES)
    assert len({m.ref for m in tx.METHODS}) == 40


def test_classes_1_to_9_arbitrate_and_10_to_20_fuse():
    # §2.2: "classes indexed from 1 to 9 ... arbitration, 10 to 20 ... command fusion"
    assert [k for k, c in tx.CLASSES.items() if not c.fusion] == list(range(1, 10))


def test_every_class_is_a_distinct_leaf_of_the_tree():
    g = tx.classification_graph()
    assert nx.is_tree(g)
    leaves = [n for n in g if g.out_degree(n) == 0]
    assert sorted(g.nodes[n]["number"] for n in leaves) == list(range(1, 21))
    paths = [c.path() for c in tx.CLASSES.values()]
    assert len(set(paths)) == 20
    g = tx.classification_graph(with_methods=True)
    assert nx.is_tree(g) and sum(1 for _, d in g.nodes(data=True) if "method" in d) == 40


def test_memory_lists_of_section_2_2_against_the_table():
    # §2.2's prose lists references with / without memory; all agree with Table 2.1
    # except [44] (Action Map, class 17: without memory), shown on the taxonomy page
    by_ref = {m.ref: m for m in tx.METHODS}
    wrong = [r for memory, refs in tx.MEMORY_CITED.items() for r in refs
             if tx.CLASSES[by_ref[r].cls].memory != memory]
    assert wrong == [44]


@pytest.mark.parametrize("bad", [0, 21, "3", True])
def test_methods_in_bad_input(bad):
    with pytest.raises(FDESValueError, match="number: expected a class number 1–20"):
        tx.methods_in(bad)
