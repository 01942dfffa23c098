"""Pictures: the shared style (:mod:`.style`); a finished plan in 3-D with depth cues
(:mod:`.plan`, :mod:`.depth`) and rendered by PyBullet (:mod:`.scene`, :mod:`.bullet_plan`,
:mod:`.bullet_figure`); its closest approach to the balls (:mod:`.approach`); and
animations (:mod:`.animate`)."""
