from hydromount.cli import main

raise SystemExit(main())
