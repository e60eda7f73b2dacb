"""The browser GUI: a page served on 127.0.0.1 that shows the simulated robot live and changes
what it plays while it runs (:mod:`icub_cpg.gui.page`)."""
