"""Tool stiffness identification from measured displacement under known force; MCAP bag recording and replay."""
