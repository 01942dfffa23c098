"""Pictures: the shared style (:mod:`.style`) and animations (:mod:`.animate`)."""
