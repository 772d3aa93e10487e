// fixture: only its existence matters to the graph tests
